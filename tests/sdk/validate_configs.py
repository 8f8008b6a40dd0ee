#!/usr/bin/python3
"""Validates pipelines against `kestrel schema` with a real JSON Schema
validator (python3-jsonschema, draft 2020-12).

  validate_configs.py SCHEMA --valid FILE... --invalid FILE...

Every --valid file must pass, every --invalid file must fail. Prints one line
per file and a closing 'N passed, N failed' line."""
import sys

import jsonschema
import yaml

schema_path = sys.argv[1]
groups, mode = {"--valid": [], "--invalid": []}, None
for arg in sys.argv[2:]:
    if arg in groups:
        mode = arg
    else:
        groups[mode].append(arg)
with open(schema_path) as f:
    schema = __import__("json").load(f)
jsonschema.Draft202012Validator.check_schema(schema)
validator = jsonschema.Draft202012Validator(schema)
passed = failed = 0
for expect_valid, files in ((True, groups["--valid"]), (False, groups["--invalid"])):
    for path in files:
        with open(path) as f:
            doc = yaml.safe_load(f)
        errors = sorted(validator.iter_errors(doc), key=lambda e: list(e.absolute_path))
        ok = (not errors) == expect_valid
        passed += ok
        failed += not ok
        status = "ok  " if ok else "FAIL"
        detail = "; ".join(f"{'.'.join(map(str, e.absolute_path))}: {e.message}" for e in errors[:3])
        print(f"{status} {'valid  ' if expect_valid else 'invalid'} {path}" + (f"  ({detail})" if detail else ""))
print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
