# Shared by the MPI tests (ranks_test.sh, ranks_faults_test.sh, slurm_test.sh): starting a job, comparing results.
# Sourced, not run.

# Open MPI refuses to run as root and to start more ranks than cores unless told; the tests run as root in
# containers and start 3 ranks on 2 cores. One OpenMP thread per rank: the ranks share the cores.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
ranks_mpirun() {
  local r=$1
  shift
  mpirun --oversubscribe -np "$r" "$@"
}

fail() {
  echo "FAILED: $*"
  exit 1
}

# An HDF5 file's content at 17 significant digits (doubles exactly), without the run summaries' wall times and
# without the first line (it names the file).
h5_content() {
  h5dump -m %.17g "$1" | sed 1d | awk '
    /ATTRIBUTE "wall_seconds"/ { skip = 1; depth = 0 }
    skip { depth += gsub(/\{/, "{"); depth -= gsub(/\}/, "}"); if (depth <= 0 && /\}/) skip = 0; next }
    { print }'
}
same_h5() { diff <(h5_content "$1") <(h5_content "$2") > /dev/null; }

drop_last_column() { sed 's/,[^,]*$//' "$1"; }
# study.csv without its wall time and peak memory columns (7 and 8).
study_rows() { awk -F, 'BEGIN { OFS = "," } !/^#/ { $7 = ""; $8 = ""; print }' "$1"; }

# Two calibration folders hold the same result: the fitted model, the log and the history (but their wall
# times), the fitted curve and its final states.
same_calibration() {
  cmp "$1/fitted.toml" "$2/fitted.toml" || return 1
  diff <(drop_last_column "$1/log.csv") <(drop_last_column "$2/log.csv") || return 1
  diff <(drop_last_column "$1/history.csv") <(drop_last_column "$2/history.csv") || return 1
  cmp "$1/fit.csv" "$2/fit.csv" || return 1
  if [ -f "$1/posterior.csv" ] || [ -f "$2/posterior.csv" ]; then cmp "$1/posterior.csv" "$2/posterior.csv" || return 1; fi
  same_h5 "$1/fit.h5" "$2/fit.h5" || { echo "fit.h5 differs"; return 1; }
}

# Every file of two calibration folders, by name: the same names, and each file the same but for what is measured
# rather than computed. Left out: the wall-time columns of log.csv and history.csv (their last, checked to be
# wall_seconds), the wall times of fit.h5 (h5_content), the "Wall time N s" of report.md, and .aerobpm.lock, the
# lock that names the process which wrote the folder (its pid and start time). A file without a rule fails, so that
# a new output is compared or left out on purpose. Prints what differs.
same_calibration_folder() {
  local a=$1 b=$2 f name
  diff <(cd "$a" && find . -type f | sort) <(cd "$b" && find . -type f | sort) || { echo "different files"; return 1; }
  while IFS= read -r f; do
    name=${f#./}
    case $name in
      .aerobpm.lock) continue ;;
      log.csv | history.csv)
        for d in "$a" "$b"; do
          grep -m1 '^stage,' "$d/$name" | grep -q ',wall_seconds$' || { echo "$d/$name: last column is not wall_seconds"; return 1; }
        done
        diff <(drop_last_column "$a/$name") <(drop_last_column "$b/$name") > /dev/null || { echo "$name differs"; return 1; } ;;
      report.md)
        diff <(sed 's/Wall time [0-9]* s\./Wall time (measured) s./' "$a/$name") \
          <(sed 's/Wall time [0-9]* s\./Wall time (measured) s./' "$b/$name") || { echo "$name differs"; return 1; } ;;
      *.h5) same_h5 "$a/$name" "$b/$name" || { echo "$name differs"; return 1; } ;;
      fitted.toml | fit.csv | fit.xdmf | posterior.csv | *.png) cmp "$a/$name" "$b/$name" || return 1 ;;
      *) echo "no rule to compare $name"; return 1 ;;
    esac
  done < <(cd "$a" && find . -type f | sort)
}
