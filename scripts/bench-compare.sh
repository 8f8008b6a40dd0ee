#!/usr/bin/env bash
# Two builds on the same runs, alternating, so that the ratio between them is
# measured under the same load (docs/performance.md): the study scenario with
# every factor (150 s, seed 1), fixed-lag at 1, 3 and 10 s windows and the
# batch, each REPEAT times per build. Prints the median per build and the
# ratio new / old of wall time and of the update latency (median, p99).
# --recordings adds the bundled real recordings (configs/datasets/: pyshoe,
# ansfl, robot_localization; those whose data is in ../shared/data), fixed-lag
# at their configured window and batch.
#
#   scripts/bench-compare.sh OLD_BUILD_DIR NEW_BUILD_DIR [--repeat N] [--recordings] [-o DIR]
#
# A build dir is a build or install tree with bin/kestrel (e.g. a clean clone's
# build/ at the commit to compare against). Not part of the test suite.
set -euo pipefail
[ $# -ge 2 ] || { sed -n '2,14p' "$0"; exit 2; }
old=$(realpath -m "$1") new=$(realpath -m "$2")
shift 2
repeat=3
recordings=0
out=results/bench-compare
while [ $# -gt 0 ]; do
  case "$1" in
    --repeat) repeat="$2"; shift ;;
    --recordings) recordings=1 ;;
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
runs=("study fixed_lag 1" "study fixed_lag 3" "study fixed_lag 10" "study batch 3")
if [ "$recordings" = 1 ]; then
  for name in pyshoe_vicon_zupt ansfl_quadrotor robot_localization_test1; do
    # A recording whose data is absent is left out (its config names the file).
    if "$new/bin/kestrel" validate "configs/datasets/$name.yaml" > /dev/null 2>&1; then
      runs+=("$name fixed_lag -" "$name batch -")
    else
      echo "bench-compare: configs/datasets/$name.yaml does not validate here (data absent?): left out" >&2
    fi
  done
fi
: > "$out/rows.tsv"
echo "bench-compare: load $(cut -d' ' -f1-3 /proc/loadavg); old $old, new $new, $repeat repeats"
for r in $(seq "$repeat"); do
  for spec in "${runs[@]}"; do
    set -- $spec
    if [ "$1" = study ]; then
      config=configs/study/uav_ugv.yaml
      args=("${factors[@]}" --set "estimator.window_s=$3")
      label="$2 $3"
    else
      config="configs/datasets/$1.yaml"
      args=()
      label="$1 $2"
    fi
    for which in old new; do
      b=$old; [ "$which" = new ] && b=$new
      dir="$out/runs/$which-$1-$2-$3-$r"
      printf '+ %s run %s ... --set estimator.type=%s -o %s\n' "$b/bin/kestrel" "$config" "$2" "$dir"
      rm -rf "$dir"
      if ! "$b/bin/kestrel" run "$config" ${args[@]+"${args[@]}"} --set "estimator.type=$2" \
        -o "$dir" > "$dir.log" 2>&1; then
        echo "bench-compare: this run failed (not counted): $dir.log" >&2
        continue
      fi
      /usr/bin/python3 - "$dir/summary.json" "$which" "$label" >> "$out/rows.tsv" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
est = s.get("estimator", {})
lat = est.get("update_latency_ms", {})
rms = float("nan")
for body in s["bodies"].values():  # the first body with truth metrics
    m = body.get("metrics", {}).get("position_m", {}).get("3d", {})
    if "rms" in m:
        rms = m["rms"]
        break
print("\t".join([sys.argv[2], sys.argv[3], str(s["wall_time_s"]), str(lat.get("median", "nan")),
                 str(lat.get("p99", "nan")), str(rms), s["health"]["status"],
                 str(est.get("update_iterations", "nan"))]))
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
print("| run | wall s old | wall s new | new / old | latency median ms old / new | p99 ms old / new | update iterations old / new | 3D RMS m old / new |")
print("|---|---:|---:|---:|---|---|---|---|")
for run in dict.fromkeys(r[1] for r in rows):
    w0, w1 = med("old", run, 2), med("new", run, 2)
    print(f"| {run.replace('fixed_lag', 'fixed-lag').replace('batch 3', 'batch')} | {w0:.2f} | {w1:.2f} | {w1 / w0:.2f} | "
          f"{med('old', run, 3):.2f} / {med('new', run, 3):.2f} | {med('old', run, 4):.2f} / {med('new', run, 4):.2f} | "
          f"{med('old', run, 7):.0f} / {med('new', run, 7):.0f} | {med('old', run, 5):.4f} / {med('new', run, 5):.4f} |")
EOF
