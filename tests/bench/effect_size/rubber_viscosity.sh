#!/bin/bash
# Viscoelastic rubber (a Maxwell branch of share g1 = 0.5 with tau = 0.01, 0.1, 1 s) against
# elastic rubber, at two piston speeds (3 and 30 cm/s): 64 discs (d = 2 cm, 30% size spread)
# in a 0.16 m wide box, a share SOFT of them EFG rubber discs of modulus E [Pa] (node spacing
# 5 mm), rigid contacts k_n = KN [Pa/m], loaded from the deposit to 105 kPa. The packings are
# deposited with elastic rubber, then loaded with each rubber (as the diagnosis loads its
# packings). Usage: rubber_viscosity.sh OUT [E] [KN] [SOFT] [PACKINGS]
# HOLD_STRESS [Pa] > 0: a creep stage, the piston holding that stress for HOLD_TIME s (default 1).
# Then: python3 tests/bench/effect_size/table.py visc OUT. About 2-30 s per oedometer
# (3.5 min on 2 cores for E 1e6, KN 1e9, SOFT 0.5, 4 packings, two at a time with JOBS=2).
set -euo pipefail
. "$(dirname "$0")/common.sh"
OUT=$1; E=${2:-1e6}; KN=${3:-1e9}; SOFT=${4:-0.5}; N=${5:-4}
mkdir -p "$OUT"; cd "$OUT"

# soft_config SEED G1 TAU: disc_config's grains with the rubber share.
soft_config() {
  disc_config 0.16 64 0.1 0.01 linear "$KN" "$1" 2650 | sed "/^\[contact\]/i\\
soft_fraction = $SOFT\\
[grains.soft]\\
E = $E\\
node_spacing = 0.005\\
damping = 200\\
maxwell_ratio = $2\\
maxwell_time = $3"
}

for s in $(seq 1 "$N"); do soft_config "$s" 0 0.1 > "dep$s.toml"; echo "dep$s"; done | parallel_deposits
for v in 0.03 0.3; do
  mkdir -p "v$v"
  oedo_config "$v" 105000 "$(python3 -c "print(0.0028 * 0.03 / $v)")" > "v$v/oedo.toml"
  if [ "${HOLD_STRESS:-0}" != 0 ]; then printf '[hold]\nstress = %s\nduration = %s\n' "$HOLD_STRESS" "${HOLD_TIME:-1}" >> "v$v/oedo.toml"; fi
  for run in "e 0 0.1" "0.01 0.5 0.01" "0.1 0.5 0.1" "1 0.5 1"; do
    set -- $run
    for s in $(seq 1 "$N"); do
      soft_config "$s" "$2" "$3" > "v$v/$1_$s.toml"
      echo "$PWD/dep$s $PWD/v$v/$1_$s.toml $PWD/o_${v}_$1_$s"
    done
  done
done | parallel_loads
