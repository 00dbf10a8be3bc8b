#!/bin/bash
# Hertz contacts (k_n 3.34e7 Pa/m at d_ref 1 mm) against the linear law over a k_n grid,
# in the Hertz diagnosis test's box (0.16 x 0.16 m, 63 discs, 1 cm/s to 55 kPa):
# packings deposited with the linear k_n 2e7, loaded with each law.
# Usage: hertz_linear.sh OUT [DENSITY] [PACKINGS]
# Then: python3 tests/bench/effect_size/table.py hertz OUT. About 1 s per oedometer.
set -euo pipefail
. "$(dirname "$0")/common.sh"
OUT=$1; RHO=${2:-2650}; N=${3:-8}
mkdir -p "$OUT"; cd "$OUT"
oedo_config 0.01 55000 0.0032 > oedo.toml
deposit_packings "$N" 0.16 63 0.1 2e7 "$RHO"
for run in "hertz 3.34e7" "linear 3e7" "linear 3.5e7" "linear 4e7" "linear 4.5e7" "linear 6e7" "linear 8e7"; do
  set -- $run
  for s in $(seq 1 "$N"); do
    load_packing "dep$s" "$(disc_config 0.16 63 0.1 0.01 "$1" "$2" "$s" "$RHO")" "o_$1_$2_$s"
  done
done
