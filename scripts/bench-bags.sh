#!/usr/bin/env bash
# Read throughput of the ROS 2 (rosbag2) and ROS1 (rosbag) data sources on the same recording
# (docs/performance.md, "Reading bags"); not part of the test suite.
#
#   scripts/bench-bags.sh [--duration S] [--repeat N] [-o DIR]
#
# Simulates the study scenario for S seconds (default 7800: an uncompressed MCAP of about
# 1 GB) with the same seed into: a ROS 2 bag with uncompressed MCAP chunks, one with zstd
# chunks, one in SQLite, and the ROS1 bag; then kestrel_bench_bag_read reads every topic of
# each through its data source plugin (N repeats, median; peak RSS per reading process) and
# prints messages per second, with ratios against the uncompressed MCAP bag.
# Needs about 2.5x the MCAP size of free disk in DIR (default results/bench-bags) and about
# 0.5 GB of memory per 1000 s simulated (the simulator holds its samples).
set -euo pipefail
cd "$(dirname "$0")/.."
build="${KESTREL_BUILD_DIR:-build}"
out=results/bench-bags
duration=7800
repeat=3
while [ $# -gt 0 ]; do
  case "$1" in
    --duration) duration="$2"; shift ;;
    --repeat) repeat="$2"; shift ;;
    -o) out="$2"; shift ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    *) echo "bench-bags: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
  shift
done
mkdir -p "$out"
sim() {  # sim NAME SETS...
  local name="$1"; shift
  if [ "$(cat "$out/$name/.done" 2>/dev/null)" != "$duration $*" ]; then  # made with other settings: again
    echo "+ kestrel simulate ... --set duration=$duration $* -o $out/$name"
    rm -rf "${out:?}/$name"
    "$build/bin/kestrel" simulate configs/scenarios/uav_ugv.yaml --seed 1 --set "duration=$duration" "$@" -o "$out/$name" >/dev/null
    echo "$duration $*" >"$out/$name/.done"
  fi
}
sim mcap --set output.bag=false --set output.rosbag2=true --set output.rosbag2_compression=none
sim zstd --set output.bag=false --set output.rosbag2=true
sim sqlite --set output.bag=false --set output.rosbag2=true --set output.rosbag2_storage=sqlite3
sim ros1
echo "+ $build/bin/kestrel_bench_bag_read (repeat $repeat)"
"$build/bin/kestrel_bench_bag_read" "$out/mcap/uav_ugv_ros2" "$out/zstd/uav_ugv_ros2" "$out/sqlite/uav_ugv_ros2" \
  "$out/ros1/uav_ugv.bag" --repeat "$repeat" | tee "$out/results.md"
