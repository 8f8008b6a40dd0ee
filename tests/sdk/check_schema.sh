#!/usr/bin/env bash
# `kestrel schema` validates every shipped pipeline that uses bundled plugins,
# and rejects the broken ones, with a real JSON Schema validator.
#   check_schema.sh <kestrel> <source dir> <work dir>
set -euo pipefail
kestrel=$1 src=$2 work=$3
mkdir -p "$work"
"$kestrel" schema -o "$work/pipeline.schema.json"
mapfile -t valid < <(find "$src/configs" "$src/examples/figure8" -name '*.yaml' -exec grep -L -e "^kestrel_experiment:" -e "^kestrel_scenario:" {} + | sort)
exec /usr/bin/python3 "$src/tests/sdk/validate_configs.py" "$work/pipeline.schema.json" \
  --valid "${valid[@]}" --invalid "$src"/tests/sdk/broken/*.yaml
