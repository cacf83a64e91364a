#!/usr/bin/env bash
# CI: the smoke study (three short tasks) run twice, locally and as a Slurm job array on a
# single-node cluster started here, and the collected results compared byte for byte
# (timing and logs excluded); and one task killed mid-run and resumed from its checkpoint,
# compared likewise. Run from the repository root after
# `cargo build --release --features serde --example paper`.
set -euo pipefail
bin=${PAPER_BIN:-target/release/examples/paper}
work=$(mktemp -d)
slurm=examples/paper/slurm
export SLURM_LOCAL_DIR="$work/slurm"
trap '"$slurm/cluster.sh" stop || true' EXIT
"$slurm/cluster.sh" install
"$slurm/cluster.sh" start

"$bin" run smoke --data "$work/local" --jobs 2
"$bin" collect smoke --data "$work/local" --figures "$work/local-figures"

# A task killed (SIGKILL) after its first checkpoint resumes from it to the same files.
"$bin" run-task smoke --index 2 --data "$work/killed" --checkpoint-every 0.01 2>/dev/null &
pid=$!
key=$("$bin" plan smoke 2>&1 | awk '$1 == 2 {print $3}')
for _ in $(seq 1 1200); do [ -f "$work/killed/$key/checkpoint.ckpt" ] && break; sleep 0.05; done
kill -9 "$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null || true
killed=yes
if [ -f "$work/killed/$key/result.json" ]; then
    killed=no
    echo "note: the task finished before the kill; resume not exercised here (see the unit test)"
fi
"$bin" run smoke --data "$work/killed" --jobs 2 --checkpoint-every 0.01
if [ "$killed" = yes ]; then
    grep "resumed from its checkpoint" "$work/killed/$key/log.txt"
fi
diff -r -x timing.json -x log.txt -x 'progress.json' "$work/local" "$work/killed"

n=$("$bin" plan smoke --data "$work/array" 2>&1 >/dev/null | wc -l)
mkdir -p target/paper
PAPER_BIN="$bin" sbatch --wait --array=0-$((n - 1)) "$slurm/array.sbatch" smoke --data "$work/array"
"$bin" collect smoke --data "$work/array" --figures "$work/array-figures"

# Same physics bit for bit: every result and CSV, and the collected tables without the
# wall-time columns.
diff -r -x timing.json -x log.txt -x 'progress.json' "$work/local" "$work/array"
strip() { sed -E 's/\| [-0-9.e+]+ \| [-0-9.e+]+ \| [-0-9.e+]+ \|$//' "$1"; }
diff <(strip "$work/local-figures/smoke.md") <(strip "$work/array-figures/smoke.md")
echo "slurm smoke study: $n tasks, local and array results identical"
