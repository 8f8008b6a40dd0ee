#!/usr/bin/env bash
# README command 2 (and CI): install the dependencies, build, run every test;
# then the sanitizer subset (docs/reliability.md, section 6): the fuzz corpora
# replays (pipeline loader, CSV, ROS1 bag, MCAP, experiment file), the figures smoke test
# and the schema check, built with ASan + UBSan (-O1) into build-asan-ci/
# (KESTREL_SKIP_SANITIZE=1 leaves it out; scripts/sanitize.sh runs everything).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
build="${KESTREL_BUILD_DIR:-build}"
ctest --test-dir "$build" --output-on-failure -j "$(nproc)"
if [ "${KESTREL_SKIP_SANITIZE:-0}" != 1 ]; then
  targets="fuzz_pipeline_replay fuzz_csv_replay fuzz_mcap_replay fuzz_experiment_replay kestrel_cli kestrel_uav_ugv_sim"
  [ -f "$build/bin/fuzz_bag_replay" ] && targets="$targets fuzz_bag_replay"
  KESTREL_ASAN_BUILD_DIR="${KESTREL_ASAN_BUILD_DIR:-build-asan-ci}" KESTREL_ASAN_JOBS="$(nproc)" \
    KESTREL_ASAN_BUILD_TYPE=None KESTREL_ASAN_EXTRA_FLAGS=-O1 KESTREL_ASAN_TARGETS="$targets" \
    ./scripts/sanitize.sh -R '^(fuzz_replay_|figures_smoke$|schema_validates_shipped_configs$)'
fi
