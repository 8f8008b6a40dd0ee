#!/usr/bin/env bash
# The installed module: cmake --install into a fresh prefix, then, with only
# PYTHONPATH pointing there, `import kestrel` uses the installed engine, finds
# the installed plugins and command, and runs the figure-of-eight pipeline.
# Usage: installed_module.sh BUILD_DIR SOURCE_DIR WORK_DIR PYTHON FIGURE8_SIM
set -euo pipefail
build=$1 source=$2 work=$3 python=$4 sim=$5
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
"$sim" --seed 1 -o "$work/data" > /dev/null
cd "$work"
env -u KESTREL_PLUGIN_PATH PYTHONPATH="$work/prefix/lib/python3/dist-packages" "$python" - "$work" "$source" <<'PY'
import os, sys
work, source = sys.argv[1], sys.argv[2]
prefix = os.path.join(work, "prefix")
import kestrel
assert kestrel.__file__.startswith(prefix), kestrel.__file__
assert kestrel.engine_library().startswith(os.path.join(prefix, "lib")), kestrel.engine_library()
assert kestrel.plugin_search_path() == [os.path.join(prefix, "lib", "kestrel", "plugins")], kestrel.plugin_search_path()
assert kestrel.kestrel_command() == os.path.join(prefix, "bin", "kestrel"), kestrel.kestrel_command()
p = kestrel.load_pipeline(os.path.join(source, "examples", "figure8", "pipeline.yaml"),
                          {"data.dir": os.path.join(work, "data")})
assert all(f.startswith(prefix) for _, f in p.plugins), p.plugins
r = p.run(os.path.join(work, "out"), quiet=True)
assert r.status == "ok" and len(r["uav"].trajectory) > 500, r
print("installed module OK:", kestrel.__file__, len(r["uav"].trajectory), "states")
PY
