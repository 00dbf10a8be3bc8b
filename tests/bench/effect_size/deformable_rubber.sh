#!/bin/bash
# Deformable rubber (EFG Neo-Hookean discs, E [Pa], node spacing 5 mm) against rubber as
# rigid discs with their own linear contact (contact.disk.kn over a grid, contact length
# 1 cm), at 20, 40 and 60% rubber by number: 64 grains (d = 2 cm; the rigid ones seed-001
# polygons, k_n 1e9 Pa/m, mu 0.5) in a 0.16 m wide box, 3 cm/s to 105 kPa. Each
# representation has its own packings (as the diagnosis deposits them: the disc rubber with
# k_n 1e8), the disc packings loaded at each k_n of the grid. The seed 000 question: does a
# disc model fitted at 20% rubber predict 40-60%? Usage: deformable_rubber.sh OUT [E] [PACKINGS]
# Then: python3 tests/bench/effect_size/table.py defo OUT. About 20-40 s per EFG oedometer,
# 2 s per disc one (JOBS=2: two at a time).
set -euo pipefail
. "$(dirname "$0")/common.sh"
OUT=$1; E=${2:-1e6}; N=${3:-4}
KNS="2e7 5e7 1e8 2e8 5e8"
mkdir -p "$OUT"; cd "$OUT"

# mixture_config SEED FRACTION REPRESENTATION DISK_KN
mixture_config() {
  cat <<C
[run]
max_time = 3.0
seed = $1
[box]
width = 0.16
height = 1.0
[grains]
count = 64
diameter = 0.02
density = 2650
C
  if [ "$3" = soft ]; then
    printf 'soft_fraction = %s\n[grains.soft]\nE = %s\nnode_spacing = 0.005\ndamping = 200\n' "$2" "$E"
  else
    printf 'disk_fraction = %s\n' "$2"
  fi
  cat <<C
[contact]
kn = 1e9
kt = 1e9
mu = 0.5
disk_contact_length = 0.01
[contact.disk]
kn = $4
kt = $4
[contact.wall]
mu = 0.01
[safety]
max_depth_fraction = 0.3
C
}

oedo_config 0.03 105000 0.0028 > oedo.toml
for f in 0.2 0.4 0.6; do
  for s in $(seq 1 "$N"); do
    for rep in soft disk; do mixture_config "$s" "$f" "$rep" 1e8 > "dep_${rep}_${f}_$s.toml"; echo "dep_${rep}_${f}_$s"; done
  done
done | parallel_deposits
for f in 0.2 0.4 0.6; do
  for s in $(seq 1 "$N"); do
    mixture_config "$s" "$f" soft 1e8 > "load_soft_${f}_$s.toml"
    echo "$PWD/dep_soft_${f}_$s $PWD/load_soft_${f}_$s.toml $PWD/o_soft_${f}_$s"
    for k in $KNS; do
      mixture_config "$s" "$f" disk "$k" > "load_disk${k}_${f}_$s.toml"
      echo "$PWD/dep_disk_${f}_$s $PWD/load_disk${k}_${f}_$s.toml $PWD/o_disk${k}_${f}_$s"
    done
  done
done | parallel_loads
