#!/usr/bin/env bash
# Builds Kestrel with AddressSanitizer + UndefinedBehaviorSanitizer into its own
# folder (build-asan/, or $KESTREL_ASAN_BUILD_DIR; never build/) and runs the
# whole ctest suite there. Any ASan, UBSan or LeakSanitizer report aborts the
# process that made it, so the test that ran it fails.
#   scripts/sanitize.sh [ctest arguments...]     e.g. scripts/sanitize.sh -R config
# Environment: KESTREL_ASAN_BUILD_DIR (build folder), KESTREL_ASAN_JOBS (build
# and ctest parallelism, default 2), KESTREL_ASAN_BUILD_TYPE (default
# RelWithDebInfo; CI's subset: None with KESTREL_ASAN_EXTRA_FLAGS=-O1, no debug
# information, which builds about twice as fast), KESTREL_ASAN_TARGETS (build only these targets, with what
# they depend on; default all: give the matching ctest -R).
#
# CI runs a subset (scripts/test.sh, docs/reliability.md section 6): the fuzz
# corpora replays (pipeline loader with extends and overrides, CSV, ROS1 bag,
# MCAP, experiment file), the figures smoke test (simulator, runs, figure script)
# and the schema check of the shipped configs.
#
# Every target of the project (engine, CLI, simulators, bundled plugins, test
# plugins, tests) gets the same flags, so the plugins that Boost.DLL dlopen()s
# are instrumented too and resolve the sanitizer runtime from the executable,
# which links it first. The out-of-tree SDK test (tests/sdk/out_of_tree_examples.sh)
# configures its own projects during ctest: CXXFLAGS/LDFLAGS are exported so
# that CMake initialises those builds with the same flags.
set -euo pipefail
cd "$(dirname "$0")/.."
src=$(pwd)
build="${KESTREL_ASAN_BUILD_DIR:-build-asan}"
jobs="${KESTREL_ASAN_JOBS:-2}"
build_type="${KESTREL_ASAN_BUILD_TYPE:-RelWithDebInfo}"
if [ "$(realpath -m "$build")" = "$(realpath -m build)" ]; then
  echo "sanitize: refusing to use build/ (the regular build); set KESTREL_ASAN_BUILD_DIR elsewhere" >&2
  exit 2
fi

san_flags="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined ${KESTREL_ASAN_EXTRA_FLAGS:-}"
link_flags="-fsanitize=address,undefined"

# The Python module is left out: its tests run the uninstrumented /usr/bin/python3,
# which cannot load an ASan-built extension first.
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE="$build_type" -DKESTREL_BUILD_PYTHON=OFF \
  -DCMAKE_CXX_FLAGS="$san_flags" \
  -DCMAKE_EXE_LINKER_FLAGS="$link_flags" \
  -DCMAKE_SHARED_LINKER_FLAGS="$link_flags" \
  -DCMAKE_MODULE_LINKER_FLAGS="$link_flags"
if [ -n "${KESTREL_ASAN_TARGETS:-}" ]; then
  # shellcheck disable=SC2086  # a list of target names
  cmake --build "$build" -j "$jobs" --target ${KESTREL_ASAN_TARGETS}
else
  cmake --build "$build" -j "$jobs"
fi

# Any report fails the test. detect_leaks=1 with the documented third-party
# suppressions only (scripts/lsan.supp).
# Reports also go to files under $build/sanitizer-reports: many tests run the
# kestrel CLI or a simulator as a child process and may only check that it
# failed, so a child's report would not fail its test by itself. After ctest,
# any report file fails this script and is printed.
reports="$(realpath -m "$build")/sanitizer-reports"
rm -rf "$reports"
mkdir -p "$reports"
common="halt_on_error=1:abort_on_error=1:log_path=$reports/report:log_exe_name=1"
export ASAN_OPTIONS="$common:detect_leaks=1:strict_string_checks=1:check_initialization_order=1:print_summary=1"
export UBSAN_OPTIONS="$common:print_stacktrace=1:report_error_type=1"
export LSAN_OPTIONS="suppressions=$src/scripts/lsan.supp:print_suppressions=1"
# Out-of-tree projects configured by the tests get the same instrumentation.
export CXXFLAGS="$san_flags"
export LDFLAGS="$link_flags"

rc=0
ctest --test-dir "$build" --output-on-failure -j "$jobs" "$@" || rc=$?
shopt -s nullglob
# Reports made inside the rosbag source's check process (ProbeBag, which reads
# a bag in a forked child precisely so that librosbag's memory errors on
# damaged bytes stay there) are contained by design: listed, not failures.
found=()
contained=0
for f in "$reports"/report*; do
  if grep -q " in ProbeBag " "$f"; then
    contained=$((contained + 1))
  else
    found+=("$f")
  fi
done
[ "$contained" -eq 0 ] ||
  echo "sanitize: $contained report(s) from librosbag inside the rosbag source's check process (contained by design; $reports)"
if [ ${#found[@]} -gt 0 ]; then
  echo "sanitize: ${#found[@]} sanitizer report file(s) in $reports:" >&2
  for f in "${found[@]}"; do
    echo "===== $f" >&2
    cat "$f" >&2
  done
  [ "$rc" -ne 0 ] || rc=1
fi
[ "$rc" -eq 0 ] && echo "sanitize: all tests passed, no sanitizer report"
exit "$rc"
