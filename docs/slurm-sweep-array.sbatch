#!/bin/bash
# A cipg sweep as a Slurm job array without MPI: task i of N computes shard i/N (the runs whose
# global index mod N == i) into its own folder; a dependent job merges the shards.
#   sbatch docs/slurm-sweep-array.sbatch configs/sweeps/chain-regularization.toml results/chain-xi
# Every task reads the same sweep file and writes only its own folder, so tasks need no shared
# state beyond the file system; a failed or pre-empted task is simply resubmitted (--resume
# keeps the runs it had finished).
#SBATCH --job-name=cipg-sweep
#SBATCH --array=0-15
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
spec="$1"
out="$2"
n="${SLURM_ARRAY_TASK_COUNT:-16}"
i="${SLURM_ARRAY_TASK_ID}"
mkdir -p "$out.shards"
# --resume: a requeued task continues where it stopped (and starts fresh if the folder is empty)
./build/bin/cipg sweep "$spec" --shard "$i/$n" -j "${SLURM_CPUS_PER_TASK}" --no-progress --no-figures \
  -o "$out.shards/$i" --resume

# Afterwards, once (e.g. `sbatch --dependency=afterok:<array job id> --wrap "..."`):
#   ./build/bin/cipg sweep merge "$out" "$out".shards/*
# merge refuses, naming the missing runs and their shard, until every shard is complete.
