#!/usr/bin/env bash
# Installs Kestrel from the build tree into a fresh prefix, then builds the
# out-of-tree example plugins against that install (never the build tree),
# runs their own tests and their pipelines.
#   out_of_tree_examples.sh <kestrel build dir> <kestrel source dir> <work dir>
set -euo pipefail
build=$1 src=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
export PATH="$work/prefix/bin:$PATH"
for ex in level_hover jsonl_source; do
  echo "== $ex"
  cmake -S "$src/examples/$ex" -B "$work/$ex" -DCMAKE_BUILD_TYPE=Release \
        -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF > "$work/$ex.configure.log"
  kestrel_dir=$(grep '^Kestrel_DIR' "$work/$ex/CMakeCache.txt" | cut -d= -f2)
  case "$kestrel_dir" in
    "$work/prefix"/*) echo "Kestrel_DIR=$kestrel_dir (install tree)";;
    *) echo "Kestrel found outside the install prefix: $kestrel_dir" >&2; exit 1;;
  esac
  cmake --build "$work/$ex" -j 2 > "$work/$ex.build.log" || { cat "$work/$ex.build.log"; exit 1; }
  ctest --test-dir "$work/$ex" --output-on-failure
done
echo "== the examples' pipelines against the JSON Schema that includes their plugins"
KESTREL_PLUGIN_PATH="$work/level_hover:$work/jsonl_source" kestrel schema -o "$work/schema.json"
/usr/bin/python3 "$src/tests/sdk/validate_configs.py" "$work/schema.json" \
  --valid "$src/examples/level_hover/pipeline.yaml" "$src/examples/jsonl_source/pipeline.yaml"
