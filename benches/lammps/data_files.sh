#!/bin/sh
# LAMMPS data files both ways (issue 11), from the repository root:
#   benches/lammps/data_files.sh
# 1. LAMMPS's write_data on a few spheres (benches/lammps/in.data_small, 2D and 3D)
#    -> tests/data/lammps/small_2d.data, small_3d.data (read by tests/io_lammps_data.rs);
# 2. LAMMPS's read_data on the files grist wrote (tests/data/lammps/grist_2d.data,
#    grist_3d.data, kept equal to grist's writer by the same test), then write_data again
#    -> tests/data/lammps/grist_2d.lammps.data, grist_3d.lammps.data (compared by the test).
# cargo test never runs LAMMPS: rerun this script and commit its output when the deck or
# grist's writer changes. Installs nothing: without `lmp` it says how to get it, exits 3.
set -eu

here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
out="$repo/tests/data/lammps"

if ! command -v lmp >/dev/null 2>&1; then
  cat >&2 <<'MSG'
error: the LAMMPS binary `lmp` is not on PATH. This script installs nothing. Get it with
  Debian/Ubuntu:  sudo apt-get update && sudo apt-get install -y lammps
MSG
  exit 3
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$here/in.data_small" "$here/in.data_readback" "$work/"
for dim in 2 3; do
  (cd "$work" && OMP_NUM_THREADS=1 lmp -in in.data_small -var dim "$dim" \
    -var out "small_${dim}d.data" -log none -screen none)
  cp "$work/small_${dim}d.data" "$out/"
  cp "$out/grist_${dim}d.data" "$work/"
  (cd "$work" && OMP_NUM_THREADS=1 lmp -in in.data_readback -var dim "$dim" \
    -var in "grist_${dim}d.data" -var out "grist_${dim}d.lammps.data" -log none -screen none)
  cp "$work/grist_${dim}d.lammps.data" "$out/"
  echo "dim $dim: wrote tests/data/lammps/small_${dim}d.data and grist_${dim}d.lammps.data" >&2
done
