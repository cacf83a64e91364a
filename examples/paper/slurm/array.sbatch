#!/usr/bin/env bash
# One task of a paper study per Slurm array element.
#
#   N=$(target/release/examples/paper plan STUDY 2>&1 >/dev/null | wc -l)
#   sbatch --array=0-$((N - 1)) examples/paper/slurm/array.sbatch STUDY [--quick] [--data DIR]
#   target/release/examples/paper collect STUDY [--quick] [--data DIR]
#
# Submit from the repository root (the job runs there). PAPER_BIN overrides the binary
# (default target/release/examples/paper, built with
# `cargo build --release --features serde --example paper`). Each task uses one core.
#SBATCH --job-name=grist-paper
#SBATCH --cpus-per-task=1
#SBATCH --output=target/paper/slurm-%A_%a.out
set -euo pipefail
: "${SLURM_ARRAY_TASK_ID:?submit with sbatch --array=...}"
export RAYON_NUM_THREADS=1
exec "${PAPER_BIN:-target/release/examples/paper}" run-task "$@" --index "$SLURM_ARRAY_TASK_ID"
