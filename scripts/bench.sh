#!/usr/bin/env bash
# The benchmarks of docs/performance.md (issue 9), in one command; not part of
# the test suite. Prints every command line it runs, then the tables.
#
#   scripts/bench.sh [--no-build] [--quick | --long] [-o DIR] [--seed N]
#
#   1. micro: build/bin/kestrel_bench_preintegration (Google Benchmark): IMU
#      preintegration per sample, with bias Jacobians and covariance, beside two
#      baselines measured in the same run (deltas only; naive dense 15x15);
#      build/bin/kestrel_bench_window_factorization: the fixed-lag window's
#      factorisation against Eigen's simplicial sparse LDL^T on the same matrix.
#   2. whole runs on the study scenario, every factor on (configs/study/uav_ugv.yaml
#      + altimeter + hover + velocity), data from `kestrel simulate
#      configs/scenarios/uav_ugv.yaml --csv`: batch and fixed_lag at 1, 3, 10 s
#      windows: wall time, x real time (data span / wall), per-update latency
#      (summary.json), peak memory (/usr/bin/time -v maximum resident set size).
#   3. scaling: the same at 150 s and 1500 s (`--set duration=1500`), with
#      --long also 15,000 s, fixed_lag (3 s) and batch.
#   4. start-up: `kestrel validate` of the study pipeline (scans and loads every
#      bundled plugin), repeated, beside `kestrel --version` (process start only).
#
# --no-build skips install-deps and the build (use the binaries in build/);
# --quick skips the 1500 s runs (about 1.5 minutes instead of about 7); --long
# adds 15,000 s (about 30 minutes more, 1.4 GB of data, 7 GB of memory for the batch).
# Results: DIR (default results/bench): results.md (the tables), runs/*/ (each
# run's summary.json and /usr/bin/time output), micro.json.
set -euo pipefail
cd "$(dirname "$0")/.."
build="${KESTREL_BUILD_DIR:-build}"
out=results/bench
seed=1
quick=0
long=0
do_build=1
while [ $# -gt 0 ]; do
  case "$1" in
    --no-build) do_build=0 ;;
    --quick) quick=1 ;;
    --long) long=1 ;;
    -o) out="$2"; shift ;;
    --seed) seed="$2"; shift ;;
    -h|--help) sed -n '2,24p' "$0"; exit 0 ;;
    *) echo "bench: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
  shift
done
mkdir -p "$out"
out=$(cd "$out" && pwd)  # absolute: the pipeline's data.dir is relative to its own file

if [ "$do_build" -eq 1 ]; then
  ./scripts/install-deps.sh
  ./scripts/build.sh
fi
kestrel="$build/bin/kestrel"
micro="$build/bin/kestrel_bench_preintegration"
for f in "$kestrel" /usr/bin/time; do
  [ -x "$f" ] || { echo "bench: $f not found (run scripts/install-deps.sh and scripts/build.sh)" >&2; exit 1; }
done

mkdir -p "$out/runs"
rows="$out/rows.tsv"
: > "$rows"
echo "bench: results in $out; machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), load $(cut -d' ' -f1-3 /proc/loadavg)"

say() { printf '+ %s\n' "$*"; }

# ---- 1. micro-benchmark -------------------------------------------------------
if [ -x "$micro" ]; then
  cmd=("$micro" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
       --benchmark_min_time=0.2 --benchmark_out="$out/micro.json" --benchmark_out_format=json)
  say "${cmd[*]}"
  "${cmd[@]}" > "$out/micro.txt" 2>&1 || { cat "$out/micro.txt"; exit 1; }
else
  echo "bench: $micro not built (Google Benchmark, libbenchmark-dev, missing?): micro-benchmark skipped"
fi
factor="$build/bin/kestrel_bench_window_factorization"
if [ -x "$factor" ]; then
  cmd=("$factor" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
       --benchmark_min_time=0.2 --benchmark_out="$out/factorization.json" --benchmark_out_format=json)
  say "${cmd[*]}"
  "${cmd[@]}" > "$out/factorization.txt" 2>&1 || { cat "$out/factorization.txt"; exit 1; }
fi

# ---- data ---------------------------------------------------------------------
durations=(150)
[ "$quick" -eq 1 ] || durations+=(1500)
[ "$quick" -eq 1 ] || [ "$long" -eq 0 ] || durations+=(15000)
for d in "${durations[@]}"; do
  dir="$out/data_${d}s_seed$seed"
  if [ ! -f "$dir/simulation.json" ] || ! grep -q "\"duration_s\": $d," "$dir/simulation.json"; then
    cmd=("$kestrel" simulate configs/scenarios/uav_ugv.yaml --csv -o "$dir" --seed "$seed"
         --set duration="$d" --set output.bag=false)
    say "${cmd[*]}"
    "${cmd[@]}" > "$out/simulate_${d}s.log"
  fi
done

# ---- 2./3. whole runs ---------------------------------------------------------
all_factors=(--set factors.altimeter.enabled=true --set factors.hover.enabled=true
             --set factors.velocity.enabled=true)
# run NAME DURATION ARGS...: one `kestrel run` under /usr/bin/time -v.
run() {
  local name="$1" d="$2"; shift 2
  local rdir="$out/runs/$name"
  rm -rf "$rdir"; mkdir -p "$rdir"
  local cmd=("$kestrel" run configs/study/uav_ugv.yaml "${all_factors[@]}"
             --set data.dir="$out/data_${d}s_seed$seed" "$@" -o "$rdir/out")
  say "${cmd[*]}"
  if ! /usr/bin/time -v -o "$rdir/time.txt" "${cmd[@]}" > "$rdir/log.txt" 2>&1; then
    echo "bench: run $name failed:"; tail -20 "$rdir/log.txt"; exit 1
  fi
  printf '%s\t%s\t%s\n' "$name" "$d" "$rdir" >> "$rows"
}

run batch_150 150 --set estimator.type=batch
# Reference: batch started from the IMU prediction (no initialisation pass); its
# read time is reading the data and building the graph, without any solve.
run batch_predict_150 150 --set estimator.type=batch --set estimator.initialization.mode=predict
for w in 1 3 10; do
  run "fixed_lag_w${w}_150" 150 --set estimator.type=fixed_lag --set estimator.window_s=$w
done
for d in "${durations[@]}"; do
  [ "$d" -eq 150 ] && continue
  run "fixed_lag_w3_$d" "$d" --set estimator.type=fixed_lag --set estimator.window_s=3
  run "batch_$d" "$d" --set estimator.type=batch
done

# ---- 4. start-up --------------------------------------------------------------
startup_cmd=("$kestrel" validate configs/study/uav_ugv.yaml "${all_factors[@]}"
             --set data.dir="$out/data_150s_seed$seed")
say "${startup_cmd[*]}   (x20, and '$kestrel --version' x20 as the baseline)"

# ---- tables -------------------------------------------------------------------
python3 - "$out" "$rows" "$quick" "$seed" "${startup_cmd[@]}" <<'PY'
import json, os, re, statistics, subprocess, sys, time

out, rows_file, quick, seed = sys.argv[1], sys.argv[2], sys.argv[3] == "1", sys.argv[4]
startup_cmd = sys.argv[5:]
lines = []
def emit(s=""):
    print(s)
    lines.append(s)

# start-up timings (measured here, before the tables, with nothing else running)
def timed(cmd, n=20):
    ts = []
    for _ in range(n):
        t0 = time.perf_counter()
        subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
        ts.append((time.perf_counter() - t0) * 1e3)
    return ts
timed(startup_cmd, 2)  # warm the page cache
validate = timed(startup_cmd)
version = timed([startup_cmd[0], "--version"])

# micro-benchmark
micro_path = os.path.join(out, "micro.json")
if os.path.exists(micro_path):
    bench = json.load(open(micro_path))
    med = {}
    for b in bench["benchmarks"]:
        if b.get("aggregate_name") == "median":
            med[b["run_name"]] = b["per_sample"] * 1e9  # s -> ns
    emit("## IMU preintegration per sample (median of 5 repetitions; ns)")
    emit()
    emit("| samples per interval | full (Jacobians + covariance) | IntegrateSamples | baseline: deltas only | baseline: naive dense 15x15 | full / deltas only | naive / full |")
    emit("|---|---|---|---|---|---|---|")
    for n in (20, 200):
        f = med.get(f"BM_Preintegration_Full/{n}")
        s = med.get(f"BM_Preintegration_IntegrateSamples/{n}")
        d = med.get(f"BM_Baseline_DeltasOnly/{n}")
        nv = med.get(f"BM_Baseline_NaiveDense15/{n}")
        emit(f"| {n} | {f:.0f} | {s:.0f} | {d:.0f} | {nv:.0f} | {f/d:.1f} | {nv/f:.1f} |")
    emit()

fact_path = os.path.join(out, "factorization.json")
if os.path.exists(fact_path):
    med = {}
    for b in json.load(open(fact_path))["benchmarks"]:
        if b.get("aggregate_name") == "median":
            med[b["run_name"]] = b["cpu_time"]  # us
    emit("## The window's linear solve: copy, factorise, solve (median of 5; CPU us)")
    emit()
    emit("| window (time steps) | block envelope LDL^T | Eigen simplicial LDL^T, analysed each solve | same, factorisation only | ratio to the envelope |")
    emit("|---|---|---|---|---|")
    for n in (11, 31, 101):
        e = med.get(f"BM_BlockEnvelope/{n}")
        a = med.get(f"BM_SimplicialLdlt_AnalysedEachSolve/{n}")
        f = med.get(f"BM_SimplicialLdlt_FactorizeOnly/{n}")
        if None in (e, a, f):
            emit(f"| {n} | (missing from {fact_path}) | | | |")
            continue
        emit(f"| {n} | {e:.1f} | {a:.1f} | {f:.1f} | {a/e:.1f} / {f/e:.1f} |")
    emit()

def parse_time(path):
    txt = open(path).read()
    rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", txt).group(1))
    el = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): ([\d:.]+)", txt).group(1)
    parts = [float(p) for p in el.split(":")]
    wall = 0.0
    for p in parts:
        wall = wall * 60 + p
    return wall, rss / 1024.0

runs = {}
for line in open(rows_file):
    name, d, rdir = line.rstrip("\n").split("\t")
    s = json.load(open(os.path.join(rdir, "out", "summary.json")))
    wall, rss = parse_time(os.path.join(rdir, "time.txt"))
    span = s["data_span_s"][1] - s["data_span_s"][0]
    est = s["estimator"]
    lat = est.get("update_latency_ms", {})
    runs[name] = dict(d=int(d), wall=wall, rss=rss, span=span, est=est, lat=lat,
                      updates=est.get("updates"), init=s["solver"].get("initialisation_seconds"),
                      read=s.get("read_time_s"), cost=s["solver"].get("final_cost") or None, health=s.get("health", {}).get("status"))

def fmt(v, f="{:.2f}"):
    return "-" if v is None else f.format(v)

emit("## Whole runs: study scenario, every factor (one run each)")
emit()
emit("| run | data s | wall s | x real time | read s | updates | latency median ms | p99 ms | max ms | peak RSS MiB | final cost | health |")
emit("|---|---|---|---|---|---|---|---|---|---|---|---|")
for name, r in runs.items():
    emit(f"| {name} | {r['span']:.0f} | {r['wall']:.2f} | {r['span']/r['wall']:.1f} | {fmt(r['read'])} | {fmt(r['updates'], '{}')} | "
         f"{fmt(r['lat'].get('median'))} | {fmt(r['lat'].get('p99'))} | {fmt(r['lat'].get('max'))} | {r['rss']:.0f} | "
         f"{fmt(r['cost'], '{:.0f}')} | {r['health']} |")
emit()
b = runs.get("batch_150")
if b and b["init"] is not None:
    emit(f"batch_150: {b['init']:.2f} s of the {b['wall']:.2f} s are the fixed-lag initialisation pass "
         f"({b['est'].get('initialization', {}) or '10 s window every 1 s'}); the final solve(s) and outputs the rest.")
    p = runs.get("batch_predict_150")
    if p:
        emit(f"Reading the 150 s of data and building the graph, without any solve (batch_predict_150's read time): "
             f"{p['read']:.2f} s, {p['span']/p['read']:.0f}x real time.")
    emit()

longer = [d for d in (1500, 15000) if f"fixed_lag_w3_{d}" in runs]
if longer:
    ds = [150] + longer
    emit("## Scaling: " + " -> ".join(f"{d} s" for d in ds) + " (ratios to 150 s; flat = 1.00)")
    emit()
    emit("| estimator | quantity | " + " | ".join(f"{d} s" for d in ds) + " | " +
         " | ".join(f"ratio {d} / 150" for d in longer) + " |")
    emit("|---|---|" + "---|" * (len(ds) + len(longer)))
    def row(label, key, get, fmt):
        rs = [runs[key(d)] for d in ds]
        vals = [get(r) for r in rs]
        emit(f"| {label} | " + " | ".join(fmt.format(v) for v in vals) + " | " +
             " | ".join(f"{v / vals[0]:.2f}" for v in vals[1:]) + " |")
    fl = lambda d: f"fixed_lag_w3_{d}"
    ba = lambda d: f"batch_{d}"
    for qn in ("median", "p99", "max"):
        row(f"fixed_lag 3 s | latency {qn} ms", fl, lambda r, qn=qn: r["lat"][qn], "{:.2f}")
    row("fixed_lag 3 s | peak RSS MiB", fl, lambda r: r["rss"], "{:.1f}")
    row("fixed_lag 3 s | wall s", fl, lambda r: r["wall"], "{:.2f}")
    row("batch | wall s", ba, lambda r: r["wall"], "{:.2f}")
    row("batch | peak RSS MiB", ba, lambda r: r["rss"], "{:.0f}")
    emit()
    emit("What the simulator produced (simulation.json; past 150 s the flight pattern repeats every 150 s):")
    emit()
    emit("| data | IMU samples | LiDAR detections | LiDAR visible fraction | longest LiDAR gap s | hover reports on |")
    emit("|---|---|---|---|---|---|")
    for d in ds:
        sim = json.load(open(os.path.join(out, f"data_{d}s_seed{seed}", "simulation.json")))
        st, sv = sim["streams"], sim.get("facts", {})
        emit(f"| {d} s | {st['uav_imu']['samples']} | {st['lidar']['samples']} | "
             f"{sv.get('lidar_visible_fraction', float('nan')):.3f} | {sv.get('lidar_longest_gap_s', float('nan')):.1f} | "
             f"{sv.get('hover_reports_on', '-')} |")
    emit()

def q(ts):
    return statistics.median(ts), min(ts), max(ts)
emit("## Start-up: 20 repetitions, ms (median / min / max)")
emit()
emit("| command | median | min | max |")
emit("|---|---|---|---|")
m = q(validate); emit(f"| kestrel validate (study pipeline, every factor) | {m[0]:.1f} | {m[1]:.1f} | {m[2]:.1f} |")
v = q(version); emit(f"| baseline: kestrel --version | {v[0]:.1f} | {v[1]:.1f} | {v[2]:.1f} |")
emit(f"| validate - baseline (medians) | {m[0]-v[0]:.1f} | | |")
emit()
open(os.path.join(out, "results.md"), "w").write("\n".join(lines) + "\n")
print(f"bench: tables written to {os.path.join(out, 'results.md')}")
PY
