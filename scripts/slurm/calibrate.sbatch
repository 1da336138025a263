#!/bin/bash
# A calibration whose evaluations are spread over the MPI ranks of one Slurm job (docs/cluster.md, "Slurm").
# Submit it from the source tree, where the job starts:
#   sbatch scripts/slurm/calibrate.sbatch CONFIG OUTPUT_DIR
#   sbatch --ntasks=2 --time=00:30:00 scripts/slurm/calibrate.sbatch tests/data/slurm_calibrate.toml results/slurm
# sbatch's options override the #SBATCH lines below. A job ended by its time limit or a failure, resubmitted as it
# is (or with another --ntasks), resumes from OUTPUT_DIR/log.csv.
#   AEROBPM: the executable (default build/app/aerobpm)
#   AEROBPM_LAUNCHER: srun (default: srun --mpi=pmix, Slurm starts the ranks) or mpirun (Open MPI's launcher inside
#     the allocation, for a Slurm without PMIx; as root it needs OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1)
#SBATCH --job-name=aerobpm-calibrate
#SBATCH --ntasks=8
#SBATCH --cpus-per-task=1
#SBATCH --time=08:00:00
#SBATCH --output=%x-%j.out
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: sbatch [OPTIONS] scripts/slurm/calibrate.sbatch CONFIG OUTPUT_DIR" >&2; exit 2; }
[ -n "${SLURM_JOB_ID:-}" ] || { echo "calibrate.sbatch: not inside a Slurm job; submit it with sbatch" >&2; exit 2; }
config=$1
out=$2
aerobpm=${AEROBPM:-build/app/aerobpm}
[ -x "$aerobpm" ] || { echo "calibrate.sbatch: no executable $aerobpm in $PWD (set AEROBPM, or submit from the source tree)" >&2; exit 2; }

# One OpenMP thread per CPU of a task. From Slurm 22.05 on srun does not inherit the job's --cpus-per-task
# (sbatch(1)): without it here every rank would be bound to one core whatever the job asked for.
threads=${SLURM_CPUS_PER_TASK:-1}
export OMP_NUM_THREADS=$threads
echo "calibrate.sbatch: job $SLURM_JOB_ID, $SLURM_NTASKS rank(s) x $threads thread(s) on $SLURM_JOB_NODELIST, launcher ${AEROBPM_LAUNCHER:-srun}"
case ${AEROBPM_LAUNCHER:-srun} in
  srun)
    srun --mpi=pmix --ntasks="$SLURM_NTASKS" --cpus-per-task="$threads" --cpu-bind=cores \
      "$aerobpm" calibrate "$config" -o "$out" ;;
  mpirun)
    # mpirun hands rank 0's stdout a pseudo-terminal: without NO_COLOR the job's output file gets colour codes.
    mpirun -np "$SLURM_NTASKS" --map-by "slot:PE=$threads" --bind-to core -x NO_COLOR=1 \
      "$aerobpm" calibrate "$config" -o "$out" ;;
  *)
    echo "calibrate.sbatch: AEROBPM_LAUNCHER must be srun or mpirun, not '$AEROBPM_LAUNCHER'" >&2
    exit 2 ;;
esac
