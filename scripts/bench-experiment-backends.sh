#!/usr/bin/env bash
# The experiment backends' cost (issue 13, docs/performance.md section 8): the
# study's eight variants over N seeds (default 20) of the 150 s scenario,
# through the local backend (-j 2) and through a single-node Slurm cluster
# started here (scripts/slurm-single-node.sh; root, slurm-wlm, munge) with two
# tasks at a time. Prints each backend's wall time of the runs, the sum of the
# runs' own times and the overhead (wall x slots / sum - 1), and checks that
# the two give the same tables. Not part of the test suite.
#
#   scripts/bench-experiment-backends.sh [--seeds N] [-o DIR] [--local-only | --slurm-only] [--runs-per-task K]
#
# --slurm-only keeps DIR/local from an earlier call (for the comparison).
set -euo pipefail
cd "$(dirname "$0")/.."
build="${KESTREL_BUILD_DIR:-build}"
seeds=20
out=results/bench/backends
local_only=0
slurm_only=0
per_task=1
while [ $# -gt 0 ]; do
  case "$1" in
    --seeds) seeds="$2"; shift ;;
    -o) out="$2"; shift ;;
    --local-only) local_only=1 ;;
    --slurm-only) slurm_only=1 ;;
    --runs-per-task) per_task="$2"; shift ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) echo "unknown argument $1" >&2; exit 2 ;;
  esac
  shift
done
mkdir -p "$out"
out=$(cd "$out" && pwd)
kestrel="$build/bin/kestrel"
exp=configs/paper/experiment.yaml
slurm_out="$out/slurm"
[ "$per_task" = 1 ] || slurm_out="$out/slurm_per$per_task"
rm -rf "$slurm_out"
if [ $slurm_only -eq 0 ]; then
  rm -rf "$out/local"
  echo "+ $kestrel experiment $exp --seeds $seeds -j 2 -q -o $out/local"
  /usr/bin/time -f "%e" -o "$out/local.time" "$kestrel" experiment "$exp" --seeds "$seeds" -j 2 -q -o "$out/local" > "$out/local.log" 2>&1
fi
if [ $local_only -eq 0 ]; then
  cluster="$out/cluster"
  scripts/slurm-single-node.sh start "$cluster"
  trap 'scripts/slurm-single-node.sh stop "$cluster" > /dev/null' EXIT
  export SLURM_CONF="$cluster/slurm.conf"
  echo "+ $kestrel experiment $exp --seeds $seeds --backend slurm --max-parallel 2 --runs-per-task $per_task -q -o $slurm_out"
  /usr/bin/time -f "%e" -o "$slurm_out.time" "$kestrel" experiment "$exp" --seeds "$seeds" --backend slurm --max-parallel 2 \
    --runs-per-task "$per_task" -q -o "$slurm_out" > "$slurm_out.log" 2>&1
fi
{
  echo "| backend | runs | wall of the runs (s) | sum of the runs' own times (s) | slots | overhead | whole command (s) |"
  echo "|---|---|---|---|---|---|---|"
  for b in local slurm slurm_per2 slurm_per4 slurm_per8; do
    [ -f "$out/$b/timing.json" ] || continue
    /usr/bin/python3 - "$out/$b/timing.json" "$b" "$(cat "$out/$b.time")" <<'PY'
import json, sys
t = json.load(open(sys.argv[1]))
print(f"| {sys.argv[2]} | {t['runs']} | {t['wall_s']:.1f} | {t['runs_own_s']:.1f} | {t.get('slots', '-')} | "
      f"{100 * t['overhead']:+.1f} % | {float(sys.argv[3]):.1f} |")
PY
  done
} | tee "$out/results.md"
if [ -d "$slurm_out" ] && [ -d "$out/local" ]; then
  for f in metrics.csv tables/rms.md tables/max.md; do
    cmp "$out/local/$f" "$slurm_out/$f" || { echo "the backends' $f differ" >&2; exit 1; }
  done
  echo "the local and Slurm ($per_task run(s) a task) backends' metrics and tables are identical" | tee -a "$out/results.md"
fi
