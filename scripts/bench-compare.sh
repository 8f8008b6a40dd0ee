#!/usr/bin/env bash
# Two builds on the same runs, alternating, so that the ratio between them is
# measured under the same load (docs/performance.md): the study scenario with
# every factor (150 s, seed 1), fixed-lag at 1, 3 and 10 s windows and the
# batch, each REPEAT times per build. Prints the median per build and the
# ratio new / old of wall time and of the update latency (median, p99).
#
#   scripts/bench-compare.sh OLD_BUILD_DIR NEW_BUILD_DIR [--repeat N] [-o DIR]
#
# A build dir is a build or install tree with bin/kestrel (e.g. a clean clone's
# build/ at the commit to compare against). Not part of the test suite.
set -euo pipefail
[ $# -ge 2 ] || { sed -n '2,11p' "$0"; exit 2; }
old=$(realpath -m "$1") new=$(realpath -m "$2")
shift 2
repeat=3
out=results/bench-compare
while [ $# -gt 0 ]; do
  case "$1" in
    --repeat) repeat="$2"; shift ;;
    -o) out=$(realpath -m "$2"); shift ;;
    *) echo "bench-compare: unknown argument $1" >&2; exit 2 ;;
  esac
  shift
done
cd "$(dirname "$0")/.."
for b in "$old" "$new"; do
  [ -x "$b/bin/kestrel" ] || { echo "bench-compare: $b/bin/kestrel not found" >&2; exit 1; }
done
mkdir -p "$out/runs"
out=$(cd "$out" && pwd)
data="$out/data"
if [ ! -f "$data/simulation.json" ]; then
  "$new/bin/kestrel" simulate configs/scenarios/uav_ugv.yaml --csv -o "$data" --seed 1 \
    --set duration=150 --set output.bag=false > "$out/simulate.log" 2>&1
fi
factors=(--set factors.altimeter.enabled=true --set factors.hover.enabled=true
         --set factors.velocity.enabled=true --set "data.dir=$data")
runs=("fixed_lag 1" "fixed_lag 3" "fixed_lag 10" "batch 3")
: > "$out/rows.tsv"
echo "bench-compare: load $(cut -d' ' -f1-3 /proc/loadavg); old $old, new $new, $repeat repeats"
for r in $(seq "$repeat"); do
  for spec in "${runs[@]}"; do
    set -- $spec
    for which in old new; do
      b=$old; [ "$which" = new ] && b=$new
      dir="$out/runs/$which-$1-$2-$r"
      printf '+ %s run configs/study/uav_ugv.yaml ... --set estimator.type=%s --set estimator.window_s=%s -o %s\n' \
        "$b/bin/kestrel" "$1" "$2" "$dir"
      rm -rf "$dir"
      if ! "$b/bin/kestrel" run configs/study/uav_ugv.yaml "${factors[@]}" --set "estimator.type=$1" \
        --set "estimator.window_s=$2" -o "$dir" > "$dir.log" 2>&1; then
        echo "bench-compare: this run failed (not counted): $dir.log" >&2
        continue
      fi
      /usr/bin/python3 - "$dir/summary.json" "$which" "$1 $2" >> "$out/rows.tsv" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
lat = s.get("estimator", {}).get("update_latency_ms", {})
rms = s["bodies"]["uav"].get("metrics", {}).get("position_m", {}).get("3d", {}).get("rms", float("nan"))
print("\t".join([sys.argv[2], sys.argv[3], str(s["wall_time_s"]), str(lat.get("median", "nan")),
                 str(lat.get("p99", "nan")), str(rms), s["health"]["status"]]))
EOF
    done
  done
done
/usr/bin/python3 - "$out/rows.tsv" <<'EOF' | tee "$out/results.md"
import sys, statistics as st
rows = [l.rstrip("\n").split("\t") for l in open(sys.argv[1]) if l.strip()]
def med(which, run, col):
    v = [float(r[col]) for r in rows if r[0] == which and r[1] == run]
    return st.median(v) if v else float("nan")
print("| run | wall s old | wall s new | new / old | latency median ms old / new | p99 ms old / new | 3D RMS m old / new |")
print("|---|---:|---:|---:|---|---|---|")
for run in dict.fromkeys(r[1] for r in rows):
    w0, w1 = med("old", run, 2), med("new", run, 2)
    print(f"| {run.replace('fixed_lag', 'fixed-lag').replace('batch 3', 'batch')} | {w0:.2f} | {w1:.2f} | {w1 / w0:.2f} | "
          f"{med('old', run, 3):.2f} / {med('new', run, 3):.2f} | {med('old', run, 4):.2f} / {med('new', run, 4):.2f} | "
          f"{med('old', run, 5):.4f} / {med('new', run, 5):.4f} |")
EOF
