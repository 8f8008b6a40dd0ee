#!/usr/bin/env bash
# setup.sh NPM_DIR: installs the npm packages of the rosbag2 interop writer into NPM_DIR.
#
# Copies package.json and package-lock.json into NPM_DIR and runs `npm ci` there, so that the
# installed versions are exactly those of the lock file and nothing lands in the source tree.
# Idempotent: when NPM_DIR/node_modules was installed from the same package.json and lock file,
# it does nothing. Concurrent calls on one NPM_DIR (ctest -j) wait for each other.
#
# Exit codes: 0 installed or already up to date; 77 (ctest's skip code) when node/npm is missing
# or the npm registry cannot be reached; otherwise npm's own failure code.
set -euo pipefail

if [ $# -ne 1 ]; then
  echo "usage: $0 NPM_DIR" >&2
  exit 2
fi
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
mkdir -p "$1"
npm_dir=$(cd "$1" && pwd)

for tool in node npm; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "rosbag2 interop: SKIP: $tool is not installed"
    exit 77
  fi
done

# One installer at a time per NPM_DIR (flock is part of util-linux; without it, no locking).
if command -v flock >/dev/null 2>&1; then
  exec 9>"$npm_dir/.setup.lock"
  flock 9
fi

# setup.sh copies the two files here after a successful install: same bytes, same install.
stamp="$npm_dir/node_modules/.kestrel-interop-installed"
if [ -f "$stamp" ] && cat "$here/package.json" "$here/package-lock.json" | cmp -s - "$stamp"; then
  echo "rosbag2 interop: npm packages in $npm_dir are up to date"
  exit 0
fi

cp "$here/package.json" "$here/package-lock.json" "$npm_dir/"
cd "$npm_dir"
status=0
npm ci --no-audit --no-fund --prefer-offline --fetch-retries=1 --fetch-retry-mintimeout=1000 \
  --fetch-retry-maxtimeout=2000 --fetch-timeout=30000 || status=$?
if [ "$status" -ne 0 ]; then
  if ! npm ping --fetch-retries=0 --fetch-timeout=10000 >/dev/null 2>&1; then
    echo "rosbag2 interop: SKIP: the npm registry cannot be reached, so the interop bags cannot be written"
    exit 77
  fi
  exit "$status"
fi
cat "$here/package.json" "$here/package-lock.json" >"$stamp"
echo "rosbag2 interop: npm packages installed in $npm_dir"
