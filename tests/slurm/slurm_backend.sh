#!/usr/bin/env bash
# The Slurm backend of `kestrel experiment` on a real single-node cluster
# (scripts/slurm-single-node.sh): a small experiment with a sweep and paired
# tables through sbatch gives the local backend's tables byte for byte; a
# cancelled task is reported with its paths and resubmitted alone; an
# experiment killed while its tasks run is picked up again without running
# any run twice; a request Slurm will never grant stops the command with the
# reason. Skips (77) without root or without slurm-wlm and munge.
# usage: slurm_backend.sh KESTREL_BIN SOURCE_DIR WORK_DIR
set -uo pipefail
kestrel=$1
src=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
cluster="$work/cluster"
fail() { echo "FAIL: $*" >&2; exit 1; }

"$src/scripts/slurm-single-node.sh" start "$cluster"
rc=$?
if [ $rc -eq 77 ]; then
  echo "SKIP: a single-node Slurm cluster needs root and the Debian packages slurm-wlm and munge (scripts/install-deps.sh)"
  exit 77
fi
[ $rc -eq 0 ] || fail "the cluster did not start"
trap '"$src/scripts/slurm-single-node.sh" stop "$cluster" >/dev/null' EXIT
export SLURM_CONF="$cluster/slurm.conf" KESTREL_SLURM_POLL_S=0.5 KESTREL_SLURM_STATUS_GRACE_S=2

cat > "$work/exp.yaml" <<YAML
kestrel_experiment: 1
name: slurm_small
pipeline: $src/configs/study/uav_ugv.yaml
scenario: {file: $src/configs/scenarios/uav_ugv.yaml, set: {duration: 30, output.bag: false, output.csv: true}}
seeds: [1, 2]
compare: {baseline: lidar}
figures: false
slurm: {time: "00:05:00", mem: 512M}
variants:
  lidar: {set: {factors.uwb.enabled: false, factors.badger.enabled: false}}
  uwb: {}
sweep:
  hover:
    set: {factors.altimeter.enabled: true, factors.hover.enabled: true}
    grid: {factors.hover.sigma: [0.01, 0.1], scenario.uwb.sigma: [0.1]}
YAML

runs=8
tables="metrics.csv tables/rms.md tables/rms.csv tables/rms.tex tables/max.md tables/max.csv tables/max.tex
        tables/paired_rms.md tables/paired_rms.csv tables/paired_rms.tex tables/paired_max.md tables/paired_max.csv
        tables/paired_max.tex sweeps.json"
same_tables() {
  for f in $tables; do cmp -s "$work/local/$f" "$1/$f" || fail "$1/$f differs from the local backend's"; done
}

# 1. The reference: the local backend.
"$kestrel" experiment "$work/exp.yaml" -o "$work/local" -j 2 -q > "$work/local.log" 2>&1 || fail "local backend: $(tail "$work/local.log")"

# 2. Through Slurm, one task at a time; the last task is cancelled while it waits.
out="$work/slurm"
"$kestrel" experiment "$work/exp.yaml" -o "$out" --backend slurm --max-parallel 1 > "$work/slurm1.log" 2>&1 &
exp_pid=$!
for _ in $(seq 1800); do grep -q "runs-1" "$out/slurm/jobs.txt" 2>/dev/null && break; sleep 0.1; done
job=$(grep "runs-1" "$out/slurm/jobs.txt" | cut -d' ' -f1)
[ -n "$job" ] || fail "no runs submission in $out/slurm/jobs.txt"
scancel "${job}_$((runs - 1))" || fail "scancel ${job}_$((runs - 1))"
wait $exp_pid
rc=$?
[ $rc -eq 3 ] || fail "expected exit 3 with a cancelled task, got $rc: $(cat "$work/slurm1.log")"
victim=$(python3 -c "import json,sys; t=json.load(open('$out/slurm/runs-1/tasks.json'))['jobs']; print(t[-1]['name'])")
grep -q "failed: $victim ended without an exit status (Slurm task ${job}_$((runs - 1)) left the queue" "$work/slurm1.log" ||
  fail "the cancelled task is not reported: $(grep failed "$work/slurm1.log")"
grep -q "Slurm's output: $out/slurm/runs-1/task_$((runs - 1)).out" "$work/slurm1.log" || fail "no path to Slurm's output"
[ ! -e "$out/runs/$victim/.done" ] || fail "the cancelled run is marked done"
grep -q '"where": "slurm '"$job"'_0 on ' "$out/runs/$(python3 -c "import json; print(json.load(open('$out/slurm/runs-1/tasks.json'))['jobs'][0]['name'])")/provenance.json" ||
  fail "provenance does not say where the run ran"

# 3. Again: only the cancelled run is submitted, and the tables are the local ones.
"$kestrel" experiment "$work/exp.yaml" -o "$out" --backend slurm > "$work/slurm2.log" 2>&1 || fail "resubmission: $(cat "$work/slurm2.log")"
grep -q "resuming: $((runs - 1)) finished run(s) kept" "$work/slurm2.log" || fail "resume count: $(cat "$work/slurm2.log")"
[ "$(python3 -c "import json; print(len(json.load(open('$out/slurm/runs-2/tasks.json'))['jobs']))")" = 1 ] || fail "more than the failed run resubmitted"
same_tables "$out"

# 4. The experiment is killed while its tasks run: the tasks go on, and the
# next command waits for them and takes their results instead of running them again.
rm -rf "$out/runs/uwb" "$out/runs/lidar"
"$kestrel" experiment "$work/exp.yaml" -o "$out" --backend slurm --runs-per-task 2 -q > "$work/slurm3.log" 2>&1 &
exp_pid=$!
for _ in $(seq 1800); do grep -q "runs-3" "$out/slurm/jobs.txt" 2>/dev/null && break; sleep 0.1; done
grep -q "runs-3" "$out/slurm/jobs.txt" || fail "no third submission"
kill -9 $exp_pid
wait $exp_pid 2>/dev/null
[ "$(python3 -c "import json; d=json.load(open('$out/slurm/runs-3/tasks.json')); print(d['runs_per_task'], len(d['jobs']))")" = "2 4" ] ||
  fail "runs-3 is not 4 runs, 2 a task"
"$kestrel" experiment "$work/exp.yaml" -o "$out" --backend slurm > "$work/slurm4.log" 2>&1 || fail "after the kill: $(cat "$work/slurm4.log")"
[ ! -d "$out/slurm/runs-4" ] || fail "runs submitted again after the kill: $(cat "$work/slurm4.log")"
same_tables "$out"
for v in uwb lidar; do
  for s in 1 2; do [ -e "$out/runs/$v/seed_$s/.done" ] || fail "$v/seed_$s not done after the kill"; done
done
# 5. A request Slurm will never grant (5 min on a partition of 1 min) stops the
# command with the reason instead of waiting forever, and cancels its arrays.
rm -rf "$out/runs/uwb"
"$kestrel" experiment "$work/exp.yaml" -o "$out" --backend slurm --partition short -q > "$work/slurm5.log" 2>&1
rc=$?
[ $rc -eq 1 ] || fail "expected exit 1 for a request above the partition's limit, got $rc: $(cat "$work/slurm5.log")"
grep -q "pending with reason PartitionTimeLimit" "$work/slurm5.log" || fail "no reason given: $(cat "$work/slurm5.log")"
[ -z "$(squeue --noheader)" ] || fail "the arrays were not cancelled: $(squeue)"

echo "slurm backend: tables identical to the local backend's; cancelled task reported and resubmitted alone; killed experiment resumed"
