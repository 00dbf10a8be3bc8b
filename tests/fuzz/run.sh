#!/usr/bin/env bash
# Builds the libFuzzer targets (preset "fuzz": clang, ASan + UBSan, build/fuzz)
# and runs each for SECONDS (default 60) from a seed corpus made by a real run.
# Not part of ctest. Usage: tests/fuzz/run.sh [SECONDS]; JOBS=n for the build.
# A finding leaves crash-*/leak-* files in build/fuzz/findings/ and exits 1.
set -euo pipefail
cd "$(dirname "$0")/../.."
secs=${1:-60}
build=build/fuzz
if [ -z "${FUZZ_PREBUILT:-}" ]; then
  cmake --preset fuzz > /dev/null
  cmake --build "$build" -j "${JOBS:-2}" --target fuzz_config fuzz_snapshot fuzz_checkpoint fuzz_dataset softgrain
fi
bin=${FUZZ_BIN:-$build/tests/fuzz}
app=${FUZZ_APP:-$build/apps/softgrain}
corpus=$build/corpus
mkdir -p "$corpus"/{config,snapshot,checkpoint,dataset} "$build/findings"
# Seeds: the example configs, and the files of a 6-grain run.
cp data/examples/*.toml tests/fuzz/seed_config.toml "$corpus/config/"
"$app" deposit tests/fuzz/seed_config.toml -o "$build/seed_run" --force -q > /dev/null || true
cp "$build"/seed_run/final.h5 "$build"/seed_run/snapshots/*.h5 "$corpus/snapshot/"
cp "$build"/seed_run/checkpoints/*.h5 "$corpus/checkpoint/"
# A dataset input is the manifest and its CSVs joined by NUL bytes (fuzz_dataset.cpp).
{ cat tests/fuzz/seed_dataset.toml; printf '\0'; cat tests/fuzz/seed_dataset_a.csv; printf '\0'
  cat tests/fuzz/seed_dataset_b.csv; } > "$corpus/dataset/seed_two_series"
{ cat tests/fuzz/seed_dataset.toml; printf '\0'; cat tests/fuzz/seed_dataset_a.csv; } > "$corpus/dataset/seed_missing_csv"
# HDF5 (not instrumented, not ours) asks malloc for terabytes on some damaged
# headers and leaks small blocks on its error paths: in a normal build the
# allocation fails and H5Fopen reports an error, which the readers turn
# into InputError. Our own readers allocate only after checking the stored
# size, so these two checks are relaxed for the HDF5 targets only.
hdf5_opts="allocator_may_return_null=1:detect_leaks=0"
status=0
for t in config snapshot checkpoint dataset; do
  echo "== fuzz_$t, $secs s"
  opts=""
  case $t in snapshot|checkpoint) opts=$hdf5_opts ;; esac
  if ! ASAN_OPTIONS="$opts" "$bin/fuzz_$t" -max_total_time="$secs" -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
       -artifact_prefix="$build/findings/$t-" "$corpus/$t" 2>&1 | tail -n 14; then
    status=1
  fi
done
exit $status
