# Shared by the effect-size scripts: the binary and a disc deposition config.
SG=${SOFTGRAIN:-$(cd "$(dirname "$0")/../../.." && pwd)/build/release/apps/softgrain}
[ -x "$SG" ] || { echo "error: $SG not found (make build, or set SOFTGRAIN)" >&2; exit 2; }
export OMP_NUM_THREADS=1

# disc_config WIDTH COUNT GRAIN_MU WALL_MU LAW KN SEED DENSITY: the diagnosis tests'
# discs (d = 2 cm, 30% size spread), box 1.4 m tall for the drop grid.
disc_config() {
  cat <<T
[run]
max_time = 3.0
seed = $7
[box]
width = $1
height = 1.4
[grains]
rigid_shape = "disk"
count = $2
diameter = 0.02
diameter_spread = 0.3
density = $8
[contact]
law = "$5"
hertz_depth = 1e-3
kn = $6
kt = $6
mu = $3
disk_contact_length = 0.01
[contact.wall]
mu = $4
[safety]
max_depth_fraction = 0.3
T
}

# oedo_config SPEED MAX_STRESS INTERVAL
oedo_config() {
  cat <<T
[piston]
velocity = $1
[stop]
max_stress = $2
max_strain = 0.6
max_time = 20
[record]
output_interval = $3
checkpoint_interval = 0
permeability_px_per_d50 = 0
[safety]
max_depth_fraction = 0.3
T
}

# deposit_packing NAME: NAME.toml into NAME/. Exit 4 (equilibrium not reached by
# run.max_time, a few small samples at a kinetic ratio of 1e-7) still leaves final.h5.
deposit_packing() {
  local rc=0
  "$SG" deposit "$1.toml" -o "$1" --force > "$1.log" 2>&1 || rc=$?
  if [ "$rc" != 0 ] && [ "$rc" != 4 ]; then echo "error: $1: softgrain deposit exit $rc (see $1.log)" >&2; exit 1; fi
}

# deposit_packings N WIDTH COUNT GRAIN_MU KN DENSITY: dep1 ... depN (seeds 1 ... N),
# linear contacts and mu_w 0.01, as the diagnosis tests prepare their packings.
deposit_packings() {
  for s in $(seq 1 "$1"); do
    disc_config "$2" "$3" "$4" 0.01 linear "$5" "$s" "$6" > "dep$s.toml"
    deposit_packing "dep$s"
  done
}

# load_packing DEP_DIR CONFIG_TEXT OUT: the oedometer on DEP_DIR's final packing with the
# loading-stage contact model CONFIG_TEXT (as the diagnosis loads its packings).
load_packing() {
  local p="$3.packing"
  rm -rf "$p"; mkdir -p "$p"
  printf '%s\n' "$2" > "$p/config.toml"
  cp "$1/final.h5" "$p/"
  local rc=0
  "$SG" oedometer oedo.toml --packing "$p" -o "$3" --force > "$3.log" 2>&1 || rc=$?
  # Exit 3: a soft linear contact penetrates beyond the bound at the top stresses; the
  # curve up to there is kept, and the table leaves the stresses it did not reach blank.
  if [ "$rc" = 3 ]; then echo "$3: stopped by the penetration bound (exit 3); curve kept" >&2
  elif [ "$rc" != 0 ]; then echo "error: $3: softgrain oedometer exit $rc (see $3.log)" >&2; exit 1; fi
}

# Many runs at once, JOBS at a time (default 1), each its own process:
# parallel_deposits reads NAMEs (deposit_packing), parallel_loads lines
# "DEP_DIR CONFIG_FILE OUT" (load_packing, with the oedo.toml beside CONFIG_FILE).
export SG
export -f deposit_packing load_packing
parallel_deposits() { xargs -P "${JOBS:-1}" -I{} bash -c 'deposit_packing {}'; }
parallel_loads() { xargs -P "${JOBS:-1}" -n 3 bash -c 'cd "$(dirname "$2")" && load_packing "$1" "$(cat "$2")" "$3"' _; }
