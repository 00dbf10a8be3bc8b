#!/bin/bash
# K0 against wall friction in the wall-friction diagnosis test's H/W 3 box
# (0.14 x 0.42 m, 146 discs, k_n 2e8 Pa/m, 3 cm/s to 105 kPa): packings deposited at
# mu_w 0.01, loaded at each mu_w. Usage: wall_k0.sh OUT [GRAIN_MU] [PACKINGS]
# Then: python3 tests/bench/effect_size/table.py k0 OUT. About 1 s per oedometer.
set -euo pipefail
. "$(dirname "$0")/common.sh"
OUT=$1; MU=${2:-0.1}; N=${3:-4}
mkdir -p "$OUT"; cd "$OUT"
oedo_config 0.03 105000 0.0028 > oedo.toml
deposit_packings "$N" 0.14 146 "$MU" 2e8 2650
for w in 0.01 0.1 0.2 0.3 0.4 0.5 0.6; do
  for s in $(seq 1 "$N"); do
    load_packing "dep$s" "$(disc_config 0.14 146 "$MU" "$w" linear 2e8 "$s" 2650)" "o_${w}_$s"
  done
done
