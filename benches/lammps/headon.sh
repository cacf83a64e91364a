#!/bin/sh
# Work precision of the head-on disk impact (docs/accuracy.md): the worst relative error of
# e_n over four touch phases (0.05, 0.3, 0.55, 0.8 of a step) at 20 to 2000 steps per contact,
# for LAMMPS (in.headon: gran/hooke, fix nve/sphere disc, without and with limit_damping)
# and for grist's integrators with and without TouchResolved (examples/collision).
#
# Usage:  benches/lammps/headon.sh > headon.tsv
# Needs the LAMMPS binary `lmp` (Debian: apt-get install lammps); installs nothing.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
command -v lmp >/dev/null 2>&1 || { echo "error: no lmp on PATH" >&2; exit 3; }
(cd "$repo" && cargo build --release --example collision >&2)
target=${CARGO_TARGET_DIR:-$repo/target}
grist="$target/release/examples/collision"
work=$(mktemp -d)
cp "$here/in.headon" "$work/"
NS=${NS:-"20.3 32.1 50.9 80.6 127.8 202.5 320.9 508.6 806.1 1277.6 2025.1"}
PHASES="0.05 0.3 0.55 0.8"
printf 'code\tlaw\tsteps_per_contact\tworst_rel_err_e_n\n'
for limit in 0 1; do
  law=literal; [ "$limit" = 1 ] && law=clamped
  for n in $NS; do
    worst=0
    for p in $PHASES; do
      line=$(cd "$work" && lmp -in in.headon -var n "$n" -var phase "$p" -var limit "$limit" \
             -log none -echo none | grep '^HEADON')
      err=$(echo "$line" | awk '{for(i=1;i<=NF;i++){split($i,a,"="); v[a[1]]=a[2]} e=v["e_n"]/v["e_closed"]-1; if(e<0)e=-e; printf "%.6e", e}')
      worst=$(awk -v a="$worst" -v b="$err" 'BEGIN{print (b>a)?b:a}')
    done
    printf 'lammps\t%s\t%s\t%s\n' "$law" "$n" "$worst"
    for integ in verlet gear6; do
      for touch in "" "--touch"; do
        worst=0
        for p in $PHASES; do
          err=$("$grist" --integrator "$integ" --normal "$law" --steps-per-contact "$n" \
                --touch-phase "$p" $touch | sed 's/.*"e_n_rel_error":\([^,}]*\).*/\1/' \
                | awk '{e=$1+0; if(e<0)e=-e; printf "%.6e", e}')
          worst=$(awk -v a="$worst" -v b="$err" 'BEGIN{print (b>a)?b:a}')
        done
        name=$integ; [ -n "$touch" ] && name="$integ+touch"
        printf '%s\t%s\t%s\t%s\n' "$name" "$law" "$n" "$worst"
      done
    done
  done
done
rm -rf "$work"
