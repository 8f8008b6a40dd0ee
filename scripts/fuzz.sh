#!/usr/bin/env bash
# Fuzzes one of Kestrel's input readers with libFuzzer (clang -fsanitize=fuzzer,
# with AddressSanitizer and UndefinedBehaviorSanitizer); docs/reliability.md.
#   scripts/fuzz.sh TARGET SECONDS [libFuzzer flags...]
#   TARGET: pipeline | csv | bag | mcap | experiment (tests/fuzz/<target>_fuzz.cpp)
#   SECONDS 0: no fuzzing; triage, store and report what the last run left
# Builds into build-fuzz/ ($KESTREL_FUZZ_BUILD_DIR; never build/), seeds a
# working corpus (build-fuzz/corpus/<target>) from the stored one
# (tests/fuzz/corpus/<target>) and from the shipped configs and data, fuzzes
# for SECONDS of wall time on $KESTREL_FUZZ_JOBS processes (default 1), then:
#   - replays every artifact libFuzzer wrote; one that fails again in the
#     fuzzer's own process is a finding (listed; exit 1). One that does not is
#     a report from inside the rosbag source's check process (ProbeBag reads
#     a bag in a forked child so that librosbag's faults stay there): counted
#     as contained;
#   - with KESTREL_FUZZ_STORE=1, merges the working corpus into a minimal one
#     and stores it in tests/fuzz/corpus/<target> (replayed by ctest);
#   - prints executions, coverage (cov: edges, ft: features) and findings.
# Limits per input: -timeout=3 s, -rss_limit_mb=1024 (instrumented; the
# configuration bound is 1 s and 256 MB uninstrumented), -max_len=65536
# (131072 for bag: the smallest whole bag of the study's topics is ~60 KB).
set -euo pipefail
cd "$(dirname "$0")/.."
src=$(pwd)
target="${1:?usage: scripts/fuzz.sh pipeline|csv|bag|mcap|experiment SECONDS [libFuzzer flags...]}"
seconds="${2:?usage: scripts/fuzz.sh TARGET SECONDS}"
shift 2
case "$target" in pipeline | csv | bag | mcap | experiment) ;; *)
  echo "fuzz: unknown target '$target' (pipeline, csv, bag, mcap, experiment)" >&2
  exit 2
  ;;
esac
build="${KESTREL_FUZZ_BUILD_DIR:-build-fuzz}"
jobs="${KESTREL_FUZZ_JOBS:-1}"
if [ "$(realpath -m "$build")" = "$(realpath -m build)" ]; then
  echo "fuzz: refusing to use build/ (the regular build); set KESTREL_FUZZ_BUILD_DIR elsewhere" >&2
  exit 2
fi
command -v clang++ >/dev/null || { echo "fuzz: clang++ not found (apt-get install clang)" >&2; exit 2; }
build=$(realpath -m "$build")

flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g"
if [ ! -f "$build/CMakeCache.txt" ]; then
  CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DKESTREL_FUZZ=ON \
    -DKESTREL_BUILD_BENCHMARKS=OFF -DCMAKE_CXX_FLAGS="$flags" \
    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
    -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" \
    -DCMAKE_MODULE_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
else
  cmake -S . -B "$build" >/dev/null  # a new target (make knows only the targets of its last configure)
fi
cmake --build "$build" -j "${KESTREL_FUZZ_BUILD_JOBS:-2}" --target "fuzz_$target" kestrel_cli kestrel_figure8_sim \
  kestrel_uav_ugv_sim >/dev/null
bin="$build/bin/fuzz_$target"

corpus="$build/corpus/$target"
findings="$build/findings/$target"
mkdir -p "$corpus" "$findings"
[ -d "tests/fuzz/corpus/$target" ] && cp -n tests/fuzz/corpus/"$target"/* "$corpus"/ 2>/dev/null || true

# Seeds from what ships: every input starts as something real.
seed() { # seed NAME < bytes
  cat >"$corpus/seed-$1"
}
head_of() { head -c "${2:-16384}" "$1"; }
case "$target" in
  pipeline)
    for f in configs/*/*.yaml examples/*/pipeline.yaml examples/figure8/clock_offset.yaml; do
      seed "$(echo "$f" | tr / _)" <"$f"
    done
    { cat examples/figure8/pipeline.yaml; printf '\n#--- base\n'; cat configs/study/uav_ugv.yaml
      printf '\n#--- set\nestimator.type=fixed_lag\nfactors.position.sigma=[0.1, 0.2, 0.3]\n'; } | seed extends_and_set
    printf 'extends: base.yaml\nname: x\n#--- base\nkestrel: 1\na: &a [1, 2]\nb: [*a, *a]\n#--- set\nb=~\n' | seed alias_extends
    ;;
  experiment)
    for f in configs/paper/experiment.yaml configs/paper/estimators.yaml; do
      [ -f "$f" ] && seed "$(echo "$f" | tr / _)" <"$f"
    done
    { sed "s#^pipeline: .*#pipeline: $src/configs/paper/pipeline.yaml#" configs/paper/experiment.yaml |
        sed "s#file: .*scenarios/uav_ugv.yaml#file: scenario.yaml#"
      printf '\n#--- scenario\n'; cat configs/scenarios/uav_ugv.yaml; } | seed with_scenario
    ;;
  csv)
    declare -A types=([imu]=imu [position]=position [truth]=pose [uwb]=range [altimeter]=range
      [vo_velocity]=velocity [hover]=flag [lidar]=position [odom]=position)
    data="$build/seed-data"
    if [ ! -d "$data/figure8" ]; then
      "$build/bin/kestrel-figure8-sim" --seed 1 --duration 2 -o "$data/figure8" >/dev/null 2>&1 || true
      "$build/bin/kestrel" simulate configs/scenarios/uav_ugv.yaml --csv --set duration=8 -o "$data/uav_ugv" \
        >/dev/null 2>&1 || true
    fi
    for f in "$data"/*/*.csv; do
      b=$(basename "$f" .csv)
      t=imu
      for k in "${!types[@]}"; do case "$b" in *"$k"*) t=${types[$k]} ;; esac; done
      { echo "{type: $t}"; head_of "$f" 8192; } | seed "$(basename "$(dirname "$f")")_$b"
    done
    { echo "{type: range, id_column: anchor}"; printf 't,anchor,range\n0.1,A1,3.2\n0.1,A2,4.5\n0.2,A1,3.3\n'; } | seed anchors
    { echo "{type: orientation, euler: zyx, columns: [r, p, y], units: [deg]}"; printf 't,r,p,y\n0,1,2,3\n1e-3,4,5,6\n'; } | seed euler
    { echo "{type: imu, stamp: {column: t_us, unit: us}, units: [g, deg/s]}"; printf 't_us,ax,ay,az,wx,wy,wz\n1,0,0,1,0,0,0\n2,0,0,1,0,0,1\n'; } | seed units
    ;;
  bag)
    data="$build/seed-data"
    [ -f "$data/bag/uav_ugv.bag" ] ||
      "$build/bin/kestrel" simulate configs/scenarios/uav_ugv.yaml --set duration=0.1 -o "$data/bag" >/dev/null 2>&1 || true
    topics='{/uav/imu: {type: imu}, /ugv/lidar/uav: {type: position}, /uwb/range: {type: range}, /uav/truth: {type: pose}, /uav/altimeter: {type: range}, /uav/autopilot/hover: {type: flag}}'
    for f in "$data"/bag/*.bag; do
      { echo "$topics"; cat "$f"; } | seed "sim_$(basename "$f")"   # whole: a bag cut short is refused at once
    done
    rl=../shared/data/robot-localization-test1-bag/test/test1.bag
    [ -f "$rl" ] && { echo '{/imu/data: {type: imu}, /odom: {type: velocity}}'; head_of "$rl" 120000; } | seed rl_test1_head
    ;;
esac

max_len=65536
[ "$target" = bag ] && max_len=131072
log="$build/fuzz-$target.log"
echo "fuzz: $target for ${seconds}s on $jobs process(es); corpus $corpus ($(ls "$corpus" | wc -l) inputs); log $log"
export ASAN_OPTIONS="detect_leaks=0:abort_on_error=0:allocator_may_return_null=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
rc=0
if [ "$seconds" -gt 0 ]; then
  parallel=()
  [ "$jobs" -gt 1 ] && parallel=(-jobs="$jobs" -workers="$jobs")
  (cd "$build" && "$bin" -max_total_time="$seconds" -timeout=3 -rss_limit_mb=1024 -max_len=$max_len -print_final_stats=1 \
    "${parallel[@]}" -artifact_prefix="$findings/" "$@" "$corpus" >"$log" 2>&1) || rc=$?
  if [ "$jobs" -gt 1 ]; then
    cat "$build"/fuzz-*.log >>"$log" 2>/dev/null || true
    rm -f "$build"/fuzz-*.log
  fi
fi

# Triage: an artifact is a finding only if it fails again in this process.
shopt -s nullglob
real=()
contained=0
triage="$build/triage/$target"
for a in "$findings"/crash-* "$findings"/leak-* "$findings"/timeout-* "$findings"/oom-*; do
  rm -rf "$triage" && mkdir -p "$triage"
  if (cd "$triage" && "$bin" -timeout=3 -rss_limit_mb=1024 -artifact_prefix="$triage/" "$a" >"$a.replay.log" 2>&1); then
    contained=$((contained + 1))
  else
    real+=("$a")
  fi
done
if [ "${KESTREL_FUZZ_STORE:-0}" = 1 ]; then
  store="tests/fuzz/corpus/$target"
  rm -rf "$build/merged-$target" && mkdir -p "$build/merged-$target"
  "$bin" -merge=1 -timeout=3 -rss_limit_mb=1024 -max_len=$max_len "$build/merged-$target" "$corpus" >>"$log" 2>&1
  rm -rf "$store" && mkdir -p "$store" && cp "$build/merged-$target"/* "$store"/
  echo "fuzz: stored $(ls "$store" | wc -l) inputs ($(du -sh "$store" | cut -f1)) in $store"
fi
execs=$(grep -h "stat::number_of_executed_units" "$log" | awk '{s += $2} END {print s + 0}')
last=$(grep -hE "^#[0-9]+.*(DONE|cov:)" "$log" | tail -1 || true)
echo "fuzz: $target: $execs executions; last status: ${last:-none}"
echo "fuzz: $target: ${#real[@]} finding(s), $contained artifact(s) contained in the rosbag check process"
for a in "${real[@]}"; do echo "  finding: $a (log $a.replay.log)"; done
[ ${#real[@]} -eq 0 ] || exit 1
[ "$rc" -eq 0 ] || { echo "fuzz: libFuzzer exited with $rc (see $log)" >&2; exit "$rc"; }
