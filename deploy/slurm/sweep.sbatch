#!/bin/bash
# An operability sweep as a Slurm job array: each array task runs one
# deterministic shard of the sweep file, then one merge joins them.
#
#   sbatch --array=0-15 deploy/slurm/sweep.sbatch SWEEP.toml OUT_DIR
#   # when the array is done:
#   gangway-sim sweep merge OUT_DIR/shard-* --out OUT_DIR/merged
#
# The shard comes from SLURM_ARRAY_TASK_ID (less SLURM_ARRAY_TASK_MIN) of
# SLURM_ARRAY_TASK_COUNT; a task that is killed and resubmitted does only the
# cases its folder does not hold yet. The merged report is bit-identical to a
# single-machine `gangway-sim sweep SWEEP.toml --out DIR`.
#SBATCH --job-name=gangway-sweep
#SBATCH --array=0-15
#SBATCH --cpus-per-task=4
#SBATCH --output=gangway-sweep_%A_%a.out
set -euo pipefail
SPEC=${1:?usage: sbatch deploy/slurm/sweep.sbatch SWEEP.toml OUT_DIR}
OUT=${2:?usage: sbatch deploy/slurm/sweep.sbatch SWEEP.toml OUT_DIR}
BIN=${GANGWAY_SIM:-gangway-sim}
exec "$BIN" sweep "$SPEC" --out "$OUT/shard-$SLURM_ARRAY_TASK_ID" --jobs "${SLURM_CPUS_PER_TASK:-1}"
