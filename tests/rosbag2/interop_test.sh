#!/usr/bin/env bash
# ctest rosbag2_interop: ROS 2 bags written by an independent implementation (npm's
# @mcap/core, @foxglove/rosmsg2-serialization and sql.js; tests/rosbag2/interop/), checked by
# their own reader (verify_bags.mjs), then read by Kestrel bit-exactly (rosbag2-interop-check).
#   interop_test.sh NPM_DIR OUT_DIR CHECK_BIN
# Exits 77 (skipped) when Node.js or the npm registry is not available.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
npm_dir="$1" out="$2" check="$3"
"$here/interop/setup.sh" "$npm_dir"   # 77 when npm cannot install: ctest reports the skip
rm -rf "$out"
mkdir -p "$out"
KESTREL_NPM_DIR="$npm_dir" node "$here/interop/write_bags.mjs" "$out"
KESTREL_NPM_DIR="$npm_dir" node "$here/interop/verify_bags.mjs" "$out"
"$check" "$out"
