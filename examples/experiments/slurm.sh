#!/bin/bash
# `srmc experiment` on a Slurm cluster: learn once, run the test jobs as a job array of shards,
# then merge. Every step works in one output folder on a file system all nodes share.
#
#   bash examples/experiments/slurm.sh [PROTOCOL] [OUT] [SHARDS]
#
# submits three jobs, each waiting for the previous one to succeed:
#   1. learn:  srmc experiment PROTOCOL --out OUT --learn-only          (one task)
#   2. test:   srmc experiment PROTOCOL --out OUT --shard I/SHARDS      (array, I = 1..SHARDS)
#   3. merge:  srmc experiment PROTOCOL --out OUT --merge               (one task)
#
# Why this order: learning is one sequential run (generation after generation) that every
# shard needs. A shard that finds no finished learning in OUT learns itself, so shards started
# together would each learn the same rulebase: correct, but wasted work. Learning first, alone,
# avoids that. Each shard then runs its share of the test jobs (split by cost, the same split
# on every node) and writes one small file per job to OUT/jobs/. The last shard to finish
# writes the report; the merge step is cheap and makes the report certain even if two shards
# finish at the same moment. The report is byte for byte what an unsharded run writes.
#
# A shard that fails or is cancelled can simply be submitted again: finished jobs are kept.
set -euo pipefail

PROTOCOL=${1:-examples/experiments/paper.toml}
OUT=${2:-srm-experiment}
SHARDS=${3:-4}
SRMC=${SRMC:-srmc}
CPUS=${CPUS:-4}

learn=$(sbatch --parsable --job-name=srm-learn --cpus-per-task="$CPUS" \
  --wrap="$SRMC experiment $PROTOCOL --out $OUT --learn-only --quiet --threads $CPUS")
test=$(sbatch --parsable --job-name=srm-test --cpus-per-task="$CPUS" \
  --array=1-"$SHARDS" --dependency=afterok:"$learn" \
  --wrap="$SRMC experiment $PROTOCOL --out $OUT --shard \$SLURM_ARRAY_TASK_ID/$SHARDS --quiet --threads $CPUS")
merge=$(sbatch --parsable --job-name=srm-merge --cpus-per-task=1 \
  --dependency=afterok:"$test" \
  --wrap="$SRMC experiment $PROTOCOL --out $OUT --merge --quiet")
echo "submitted: learn $learn, test array $test (1-$SHARDS), merge $merge; report in $OUT/results.md"
