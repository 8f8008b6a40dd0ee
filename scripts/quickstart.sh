#!/usr/bin/env bash
# README command 1: install the dependencies, build, generate the bundled
# example data and run the main pipeline on it.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
build="${KESTREL_BUILD_DIR:-build}"
"$build/bin/kestrel-figure8-sim" --seed 1 --duration 60 -o examples/figure8/data
"$build/bin/kestrel" run examples/figure8/pipeline.yaml -o results/figure8
python3 - <<'PY' 2>/dev/null || cat results/figure8/summary.json
import json
s = json.load(open("results/figure8/summary.json"))
m = s["bodies"]["uav"]["metrics"]
print("position RMS 3D: %.3f m, attitude RMS: %.3f deg, %d states, %d factors" % (
    m["position_m"]["3d"]["rms"], m["attitude_rad"]["angle"]["rms"] * 57.29578,
    s["bodies"]["uav"]["states"], s["total_factors"]))
PY
