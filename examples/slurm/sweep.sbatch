#!/bin/bash
# A coxswain sweep as a Slurm job array, one task per shard, then the merge (docs/sweeps.md).
#
#   sbatch examples/slurm/sweep.sbatch SWEEP.toml OUT          # 4 shards (--array=0-3)
#   sbatch --array=0-15 examples/slurm/sweep.sbatch SWEEP.toml OUT
#
# Task I of the array runs shard I/N (`--shard auto`: I and N from SLURM_ARRAY_TASK_ID and
# SLURM_ARRAY_TASK_COUNT) into OUT/shard-I. The first task submits the merge,
# `coxswain merge OUT/shard-* --out OUT/merged`, as a job that starts only when every task of
# the array has succeeded (--dependency=afterok). OUT must be on a file system every node sees.
#
# A task that is stopped (time limit, preemption, `scontrol requeue`, a node's failure) and
# started again continues where it stopped: each shard records its finished runs in
# OUT/shard-I/progress.log. To re-run one shard by hand, give the count:
#   sbatch --array=2 --export=ALL,COXSWAIN_SHARDS=4 examples/slurm/sweep.sbatch SWEEP.toml OUT
#
# COXSWAIN names the binary (default: coxswain on PATH).
#SBATCH --job-name=coxswain-sweep
#SBATCH --array=0-3
#SBATCH --cpus-per-task=1
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=coxswain-sweep-%A_%a.out
set -euo pipefail

sweep=${1:?usage: sbatch sweep.sbatch SWEEP.toml OUT}
out=${2:?usage: sbatch sweep.sbatch SWEEP.toml OUT}
coxswain=${COXSWAIN:-coxswain}
shards=()
if [ -n "${COXSWAIN_SHARDS:-}" ]; then
    shards=(--shards "$COXSWAIN_SHARDS")
fi

# The first task, on its first start only, submits the merge.
if [ "${SLURM_ARRAY_TASK_ID}" = "${SLURM_ARRAY_TASK_MIN}" ] \
    && [ "${SLURM_RESTART_COUNT:-0}" = 0 ] && [ -z "${COXSWAIN_SHARDS:-}" ]; then
    sbatch --job-name=coxswain-merge \
        --dependency="afterok:${SLURM_ARRAY_JOB_ID}" \
        --output="$out/merge-%j.out" \
        --wrap="'$coxswain' merge '$out'/shard-* --out '$out/merged'"
fi

mkdir -p "$out"
exec "$coxswain" sweep "$sweep" --shard auto "${shards[@]}" \
    --threads "${SLURM_CPUS_PER_TASK:-1}" --out "$out/shard-${SLURM_ARRAY_TASK_ID}"
