#!/bin/sh
# A/B throughput of several builds of the `throughput` example on the LAMMPS drum beds,
# runs interleaved (A B A B ...) on one pinned core, best rate of K runs per build and N.
#
# Usage:  benches/ab.sh "N:steps ..." K BIN_A BIN_B ...
#   e.g.  cp target/release/examples/throughput /tmp/before   (at the old commit)
#         cp target/release/examples/throughput /tmp/after    (at the new commit)
#         benches/ab.sh "1000:30000 10000:6000 50000:1200" 3 /tmp/before /tmp/after
# Environment:
#   BEDS=dir         folder with drum_N<N>.data (default target/lammps-run/data, written by
#                    benches/lammps/run.sh)
#   INTEGRATOR=name  verlet (default), gear6 or euler
#   CORE=c           CPU to pin to with taskset when available (default 0)
# Prints one line per N and build: N, build, best mobile particle-steps/s.
set -eu

[ $# -ge 3 ] || { sed -n '2,14p' "$0" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
BEDS=${BEDS:-$here/../target/lammps-run/data}
INTEGRATOR=${INTEGRATOR:-verlet}
CORE=${CORE:-0}
specs=$1
k=$2
shift 2
pin=""
if command -v taskset >/dev/null 2>&1; then pin="taskset -c $CORE"; fi

rate() { # bin N steps -> rate
  $pin "$1" --scene drum --n "$2" --steps "$3" --integrator "$INTEGRATOR" \
    --lammps-data "$BEDS/drum_N$2.data" 2>/dev/null | tail -n 1 |
    sed -n 's/.*"particle_steps_per_s":\([^,]*\),.*/\1/p'
}

for spec in $specs; do
  n=${spec%%:*}
  steps=${spec##*:}
  [ -f "$BEDS/drum_N$n.data" ] || { echo "error: $BEDS/drum_N$n.data missing" >&2; exit 2; }
  best=""
  for _ in $(seq "$k"); do
    row=""
    for bin in "$@"; do
      row="$row $(rate "$bin" "$n" "$steps")"
    done
    best=$(echo "$best|$row" | awk -F'|' '{
      split($1, a, " "); m = split($2, b, " ");
      for (i = 1; i <= m; i++) { v = (a[i] == "" || b[i] + 0 > a[i] + 0) ? b[i] : a[i]; printf "%s ", v }
    }')
  done
  i=1
  for bin in "$@"; do
    printf 'N=%-6s %-28s %s\n' "$n" "$bin" "$(echo "$best" | awk -v i="$i" '{ print $i }')"
    i=$((i + 1))
  done
done
