#!/usr/bin/env bash
# scripts/kestrel_figures.py on a tiny experiment folder made from real runs:
# 2 seeds of kestrel-uav-ugv-sim, 2 variants of configs/study/uav_ugv.yaml and
# one crashed (empty) run folder. Checks that every figure is written and
# non-empty, that the crashed run is skipped with a warning, and that a folder
# without runs is an error.
#   figures_smoke.sh <kestrel> <kestrel-uav-ugv-sim> <source dir> <work dir>
set -euo pipefail
kestrel=$1 sim=$2 src=$3 work=$4
figures="$src/scripts/kestrel_figures.py"
exp="$work/exp"
rm -rf "$work"
mkdir -p "$exp"

for seed in 1 2; do
  "$sim" --seed "$seed" --set duration=20 --set "uav.hover.windows=[13,16]" \
    --set lidar.visibility=windows --set "lidar.windows=[0,20]" \
    --set output.bag=false --set output.csv=true -o "$exp/data/seed_$seed" > /dev/null
  "$kestrel" run -q "$src/configs/study/uav_ugv.yaml" --set data.dir="$exp/data/seed_$seed" \
    -o "$exp/runs/baseline/seed_$seed" > "$work/run_baseline_$seed.log" 2>&1
  "$kestrel" run -q "$src/configs/study/uav_ugv.yaml" --set data.dir="$exp/data/seed_$seed" \
    --set factors.altimeter.enabled=true -o "$exp/runs/altimeter/seed_$seed" > "$work/run_altimeter_$seed.log" 2>&1
done
mkdir -p "$exp/runs/altimeter/seed_3"              # a crashed run: no states, no summary
printf 'baseline\naltimeter\n' > "$exp/variants.txt"

fail() { echo "figures_smoke: FAIL: $*" >&2; exit 1; }

rc=0
/usr/bin/python3 "$figures" "$exp" > "$work/figures.out" 2> "$work/figures.err" || rc=$?
[ "$rc" -eq 0 ] || { cat "$work/figures.out" "$work/figures.err"; fail "kestrel_figures.py exited $rc"; }
cat "$work/figures.out" "$work/figures.err"
grep -q 'altimeter/seed_3' "$work/figures.err" || fail "no warning about the crashed run altimeter/seed_3"

expected=(rms_per_variant)
for v in baseline altimeter; do
  for f in position attitude trajectory3d error; do expected+=("${f}_$v"); done
done
for name in "${expected[@]}"; do
  for ext in png pdf; do
    path="$exp/figures/$name.$ext"
    [ -s "$path" ] || fail "$path missing or empty"
    grep -qxF "$path" "$work/figures.out" || fail "$path not in the list of files written"
  done
  head -c 8 "$exp/figures/$name.png" | od -An -tx1 | tr -d ' \n' | grep -q '^89504e470d0a1a0a$' \
    || fail "$name.png is not a PNG"
  head -c 5 "$exp/figures/$name.pdf" | grep -q '^%PDF-' || fail "$name.pdf is not a PDF"
done
count=$(find "$exp/figures" -type f | wc -l)
[ "$count" -eq $(( 2 * ${#expected[@]} )) ] || fail "$count files in figures/, expected $(( 2 * ${#expected[@]} ))"

# the other options
/usr/bin/python3 "$figures" "$exp" --variants altimeter --seed 2 --frame enu > "$work/figures_enu.out" 2>&1 \
  || { cat "$work/figures_enu.out"; fail "--variants altimeter --seed 2 --frame enu failed"; }
grep -q 'seed 2, frame enu' "$work/figures_enu.out" || fail "--seed 2 --frame enu not applied"

# no runs: a clear error and a non-zero exit
mkdir -p "$work/empty/runs"
if /usr/bin/python3 "$figures" "$work/empty" > "$work/empty.out" 2>&1; then
  fail "no error for an experiment folder without runs"
fi
grep -q 'has no runs' "$work/empty.out" || { cat "$work/empty.out"; fail "unclear message without runs"; }

echo "figures_smoke: OK (${#expected[@]} figures, PNG and PDF)"
