#!/usr/bin/env bash
# A Slurm job script for a pmbc batch study over MPI ranks (README: "Batch runs on a
# cluster"; docs/batch.md: "The MPI runner"). From the checkout, after building pmbc-mpi
# (cmake -S . -B build-mpi -DPMBC_MPI=ON && cmake --build build-mpi -j --target pmbc-mpi):
#
#   sbatch scripts/slurm-batch.sh studies/table-6-5-100-seeds.toml results.sqlite
#   sbatch --nodes=4 --ntasks-per-node=64 scripts/slurm-batch.sh big.toml big.sqlite
#
# Rank 0 reads the study and stores every result in the db, so the db is on rank 0's
# filesystem; the other ranks read the study file and its scenario files themselves, so keep
# the checkout (or at least the study, its scenarios and pmbc-mpi) on a filesystem every node
# sees. A job that ran out of time, was cancelled or lost a node leaves only whole rows:
# submit the same command again and only the missing cases run. Without Slurm the script runs
# on the local cores, which is a quick way to try it.
#
# Edit the resources below to your cluster's (or override them on the sbatch line). The
# first task is rank 0, which stores; the others run cases (about 4 ms a case of 1800 s).
#SBATCH --job-name=pmbc-batch
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=32
#SBATCH --cpus-per-task=1
#SBATCH --time=01:00:00
#SBATCH --output=pmbc-batch-%j.out
set -euo pipefail

if [ $# -ne 2 ]; then
  echo "usage: sbatch scripts/slurm-batch.sh STUDY.toml RESULTS.sqlite" >&2
  exit 2
fi
study=$1
db=$2
cd "${SLURM_SUBMIT_DIR:-.}"             # relative paths are the submitting folder's
pmbc_mpi=${PMBC_MPI_EXE:-build-mpi/app/pmbc-mpi}
if [ ! -x "$pmbc_mpi" ]; then
  echo "slurm-batch.sh: no $pmbc_mpi: build it (cmake -DPMBC_MPI=ON) or set PMBC_MPI_EXE" >&2
  exit 2
fi

# Debian's OpenMPI is built with Slurm support: inside the allocation mpirun starts one rank
# per task (SLURM_NTASKS) on the allocated nodes, without -np or a host file. Outside Slurm,
# one rank per local core. (A Slurm built with PMIx may also launch the ranks itself, with
# `srun --mpi=pmix "$pmbc_mpi" ...`; not tried.)
mpirun_args=()
if [ -z "${SLURM_JOB_ID:-}" ]; then
  mpirun_args+=(-np "$(nproc)")
fi
echo "slurm-batch.sh: $(date -Is): $pmbc_mpi batch $study --db $db on ${SLURM_NTASKS:-$(nproc)} ranks" \
     "(${SLURM_JOB_NODELIST:-$(hostname)})"
status=0
mpirun "${mpirun_args[@]}" "$pmbc_mpi" batch "$study" --db "$db" --progress lines || status=$?
echo "slurm-batch.sh: $(date -Is): exit code $status (0 ok, 1 some cases failed, 2 input error)"
exit "$status"
