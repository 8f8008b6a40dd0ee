#!/usr/bin/env bash
# Configures and builds Kestrel (Release) into build/ (or $KESTREL_BUILD_DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
build="${KESTREL_BUILD_DIR:-build}"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j "$(nproc)"
