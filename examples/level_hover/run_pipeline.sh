#!/usr/bin/env bash
# Simulates the UAV+UGV scenario and runs the level_hover pipeline on it.
#   run_pipeline.sh <kestrel> <kestrel-uav-ugv-sim> <work dir>
set -euo pipefail
kestrel=$1 sim=$2 work=$3
here=$(cd "$(dirname "$0")" && pwd)
"$sim" --seed 3 --set output.bag=false --set output.csv=true -o "$work/data"
"$kestrel" run "$here/pipeline.yaml" --set data.dir="$work/data" -o "$work/out"
grep -q '"level"' "$work/out/summary.json"
python3 -c "
import json, sys
s = json.load(open('$work/out/summary.json'))
n = s['factors']['level']['factors']
print('level_hover factors:', n)
sys.exit(0 if n > 0 else 1)"
