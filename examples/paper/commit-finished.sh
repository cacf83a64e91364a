#!/usr/bin/env bash
# Stages the folders of finished tasks (those with result.json) under DATA (default
# data/paper) for a commit; unfinished folders stay out.
set -euo pipefail
data=${1:-data/paper}
n=0
for r in "$data"/*/result.json; do
  [ -e "$r" ] || continue
  d=$(dirname "$r")
  git add -- "$d"
  n=$((n + 1))
done
echo "$n finished task folders staged"
