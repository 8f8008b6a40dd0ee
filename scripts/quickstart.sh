#!/usr/bin/env bash
# README command 1: install the dependencies, build, then the main job: the
# study's eight sensor combinations on simulated UAV+UGV data over three
# seeds (configs/paper/experiment.yaml), printing the RMS table and where the
# tables and figures are.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
build="${KESTREL_BUILD_DIR:-build}"
"$build/bin/kestrel" experiment configs/paper/experiment.yaml -o results/paper
