#!/usr/bin/env bash
# docs/cluster.md's Slurm recipe, run under Slurm: a single-node Slurm on this machine
# (scripts/slurm/localhost_slurm.sh), the calibration job script (scripts/slurm/calibrate.sbatch) submitted with
# sbatch over 2 ranks, once with srun --mpi=pmix and once with Open MPI's mpirun inside the allocation; each job's
# folder must be bitwise that of the same calibration under mpirun -np 2 without Slurm (same_calibration_folder:
# every file, wall times and the lock left out), and each job must have run over 2 ranks. Needs root and Debian's
# slurm-wlm and munge; labelled slow (about three calibrations of a minute or two each).
#   slurm_test.sh AEROBPM SOURCE_DIR
set -euo pipefail
aerobpm=$(realpath "$1")
src=$(realpath "$2")
here=$(cd "$(dirname "$0")" && pwd)
source "$here/ranks_common.sh"
slurm=$src/scripts/slurm/localhost_slurm.sh
job=scripts/slurm/calibrate.sbatch
# Relative to the source tree, where every run starts: fitted.toml and report.md name the config as it was given.
config=tests/data/slurm_calibrate.toml

for c in munged mungekey slurmctld slurmd sbatch srun; do
  command -v "$c" > /dev/null ||
    fail "Slurm and munge are not installed ($c not found): apt-get install --no-install-recommends slurm-wlm munge"
done
[ "$(id -u)" -eq 0 ] || fail "needs root: slurmd starts the jobs as their user (run ctest as root, or in a container)"

work=$(mktemp -d)
chmod 755 "$work"  # munged wants every folder above its socket searchable by all
cleanup() {
  "$slurm" stop "$work/slurm" > /dev/null 2>&1 || true
  rm -rf "$work"
}
trap cleanup EXIT
cd "$src"

t0=$SECONDS
"$slurm" start "$work/slurm" || fail "the single-node Slurm did not start"
export SLURM_CONF=$work/slurm/slurm.conf
echo "Slurm up in $((SECONDS - t0)) s; $(srun --mpi=list 2>&1 | tr '\n\t' '  ' | tr -s ' ')"

# A job's record (scontrol show job) once it has ended. sbatch --wait would do, but it polls at growing intervals:
# it returned 24 s after an 82 s job had ended.
wait_job() {
  local record
  while record=$(scontrol show job -o "$1"); do
    [[ $record =~ JobState=(PENDING|CONFIGURING|RUNNING|COMPLETING|SUSPENDED)\  ]] || { echo "$record"; return 0; }
    sleep 1
  done
  return 1
}
# The calibration's own wall time, as its report gives it.
wall_time() { grep -o 'Wall time [0-9]* s' "$1/report.md" | sed 's/Wall time //'; }
# A calibration log says how many ranks ran each batch; one rank would give the same result, so it is checked.
over_two_ranks() { grep -q "run(s) over 2 rank(s)" "$1" || fail "$1: the calibration did not run over 2 ranks"; }

t0=$SECONDS
ranks_mpirun 2 "$aerobpm" calibrate "$config" -o "$work/mpirun" > "$work/mpirun.log" 2>&1 ||
  { cat "$work/mpirun.log"; fail "the calibration under mpirun -np 2"; }
over_two_ranks "$work/mpirun.log"
echo "mpirun -np 2 without Slurm: $((SECONDS - t0)) s, calibration $(wall_time "$work/mpirun")"

for launcher in srun mpirun; do
  out=$work/sbatch_$launcher
  t0=$SECONDS
  id=$(AEROBPM=$aerobpm AEROBPM_LAUNCHER=$launcher sbatch --parsable --ntasks=2 --time=00:30:00 \
    --output="$out.out" "$job" "$config" "$out") || fail "sbatch refused the job with $launcher"
  record=$(wait_job "$id") || fail "scontrol knows no job $id"
  [[ $record == *" JobState=COMPLETED "*" ExitCode=0:0 "* ]] || {
    cat "$out.out" 2> /dev/null || true
    fail "the job with $launcher ended $(grep -o 'JobState=[^ ]*\|ExitCode=[^ ]*\|Reason=[^ ]*' <<< "$record" | tr '\n' ' ')"
  }
  over_two_ranks "$out.out"
  if grep -q $'\e' "$out.out"; then fail "$out.out holds colour codes (the job's output is a file)"; fi
  echo "sbatch, $(head -n 1 "$out.out" | sed 's/^calibrate.sbatch: //'): $((SECONDS - t0)) s from submission;" \
    "$(grep -o 'RunTime=[^ ]*' <<< "$record"), calibration $(wall_time "$out")"
  same_calibration_folder "$work/mpirun" "$out" ||
    fail "the job with $launcher differs from the run under mpirun without Slurm"
  echo "  identical to the run without Slurm: $(cd "$out" && find . -type f ! -name .aerobpm.lock | sort | tr '\n' ' ')"
done

t0=$SECONDS
"$slurm" stop "$work/slurm"
for f in "$work"/slurm/run/*.pid; do
  if [ -e "$f" ]; then fail "$f left behind by stop"; fi
done
echo "Slurm stopped in $((SECONDS - t0)) s"
echo "slurm: sbatch with srun --mpi=pmix and with mpirun, 2 ranks each, bitwise the calibration without Slurm"
