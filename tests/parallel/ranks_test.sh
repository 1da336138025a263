#!/usr/bin/env bash
# The commands that spread their work over MPI ranks give bitwise the same results for R = 1, 2 and 3 ranks as
# the same executable without mpirun (and, given a third argument, as the executable of a build without MPI):
# a compression of three specimens, a bending of three beams, a profile, a fidelity study, two calibrations with a global phase
# (Nelder-Mead and CMA-ES, the latter with its assessment and posterior) and a prediction with bands from that posterior, all on
# tiny specimens. Wall times and peak memory are measured, not computed, and are left out of the comparison;
# everything else is compared byte for byte (CSV and TOML files) or value for value at 17 digits (HDF5).
#   ranks_test.sh AEROBPM SOURCE_DIR [COMMANDS] [SERIAL_AEROBPM]
# COMMANDS: some of "compress bend profile study calibrate" (default: all).
set -euo pipefail
aerobpm=$1
data=$2/tests/data
commands=${3:-compress bend profile study calibrate}
serial=${4:-}
here=$(cd "$(dirname "$0")" && pwd)
source "$here/ranks_common.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# One command into $work/<name>_<R>: R = 0 without mpirun, s with the serial build's executable.
run() {
  local r=$1 name=$2
  shift 2
  local out=$work/${name}_$r
  case $r in
    0) "$aerobpm" "$@" -o "$out" > "$out.log" 2>&1 ;;
    s) "$serial" "$@" -o "$out" > "$out.log" 2>&1 ;;
    *) ranks_mpirun "$r" "$aerobpm" "$@" -o "$out" > "$out.log" 2>&1 ;;
  esac || { cat "$out.log"; fail "$name with R=$r"; }
}

references=(0)
[ -n "$serial" ] && references+=(s)
ranks=(1 2 3)

wanted() { [[ " $commands " == *" $1 "* ]]; }

# compress: the K = 3 specimens spread over the ranks.
wanted compress && for r in "${references[@]}" "${ranks[@]}"; do run "$r" compress compress "$data/ranks_compress.toml"; done
wanted compress && for r in "${references[@]:1}" "${ranks[@]}"; do
  cmp "$work/compress_0/compression.csv" "$work/compress_$r/compression.csv" || fail "compress R=$r: compression.csv"
  same_h5 "$work/compress_0/compression.h5" "$work/compress_$r/compression.h5" || fail "compress R=$r: compression.h5"
done
wanted compress && echo "compress: R = ${ranks[*]} ${references[*]:1} identical to the run without mpirun"

# bend: the K = 3 beams spread over the ranks.
wanted bend && for r in "${references[@]}" "${ranks[@]}"; do run "$r" bend bend "$data/ranks_bend.toml"; done
wanted bend && for r in "${references[@]:1}" "${ranks[@]}"; do
  cmp "$work/bend_0/bending.csv" "$work/bend_$r/bending.csv" || fail "bend R=$r: bending.csv"
  cmp "$work/bend_0/supports.csv" "$work/bend_$r/supports.csv" || fail "bend R=$r: supports.csv"
  same_h5 "$work/bend_0/bending.h5" "$work/bend_$r/bending.h5" || fail "bend R=$r: bending.h5"
done
wanted bend && echo "bend: R = ${ranks[*]} ${references[*]:1} identical to the run without mpirun"

# profile: its 7 points x 2 specimens.
wanted profile && for r in "${references[@]}" "${ranks[@]}"; do
  run "$r" profile profile "$data/ranks_calibrate.toml" --steps -0.1 0 0.1
done
wanted profile && for r in "${references[@]:1}" "${ranks[@]}"; do
  cmp "$work/profile_0/profile.csv" "$work/profile_$r/profile.csv" || fail "profile R=$r: profile.csv"
done
wanted profile && echo "profile: identical"

# study: its 3 settings, one per rank and round.
wanted study && for r in "${references[@]}" "${ranks[@]}"; do run "$r" study study "$data/ranks_study.toml"; done
wanted study && for r in "${references[@]:1}" "${ranks[@]}"; do
  diff <(study_rows "$work/study_0/study.csv") <(study_rows "$work/study_$r/study.csv") || fail "study R=$r: study.csv"
  for setting in "$work"/study_0/n*/; do
    s=$(basename "$setting")
    cmp "$setting/compression.csv" "$work/study_$r/$s/compression.csv" || fail "study R=$r: $s/compression.csv"
  done
done
wanted study && echo "study: identical"

# calibrate: step 1, the global phase and two starts, K = 2 specimens per evaluation.
wanted calibrate && for r in "${references[@]}" "${ranks[@]}"; do run "$r" calibrate calibrate "$data/ranks_calibrate.toml"; done
wanted calibrate && for r in "${references[@]:1}" "${ranks[@]}"; do
  same_calibration "$work/calibrate_0" "$work/calibrate_$r" || fail "calibrate R=$r"
done
if wanted calibrate; then
  grep -q "computed ahead" "$work/calibrate_2.log" || fail "calibrate R=2 computed nothing ahead"
  echo "calibrate: identical ($(grep -c '' "$work/calibrate_0/log.csv") log lines)"
fi
# calibrate with CMA-ES: each generation one batch of (point, specimen) items over the ranks; then the assessment and
# the posterior, whose designs are batches too.
wanted calibrate && for r in "${references[@]}" "${ranks[@]}"; do
  run "$r" calibrate_cmaes calibrate "$data/ranks_calibrate_cmaes.toml"
done
wanted calibrate && for r in "${references[@]:1}" "${ranks[@]}"; do
  same_calibration "$work/calibrate_cmaes_0" "$work/calibrate_cmaes_$r" || fail "calibrate with CMA-ES R=$r"
done
wanted calibrate && { grep -q '^\[fit.posterior\]' "$work/calibrate_cmaes_0/fitted.toml" || fail "calibrate with CMA-ES: no posterior"; }
wanted calibrate && echo "calibrate with CMA-ES (its assessment and posterior too): identical ($(grep -c '' "$work/calibrate_cmaes_0/log.csv") log lines)"
# predict with bands: each target's posterior samples one batch over the ranks (the CMA-ES calibration's model).
wanted calibrate && for r in "${references[@]}" "${ranks[@]}"; do
  run "$r" predict predict "$data/ranks_predict.toml" --model "$work/calibrate_cmaes_0/fitted.toml"
done
wanted calibrate && for r in "${references[@]:1}" "${ranks[@]}"; do
  for f in prediction.md band_1_g_L.csv band_5_g_L.csv predicted_1_g_L.csv predicted_5_g_L.csv; do
    cmp "$work/predict_0/$f" "$work/predict_$r/$f" || fail "predict R=$r: $f"
  done
done
wanted calibrate && echo "predict with bands: identical"
echo "$commands: identical for R = ${ranks[*]} and without mpirun${serial:+, and with the build without MPI}"
