"""Pipelines: load (validated as by ``kestrel validate``), run (as ``kestrel run``)."""

import json
import os

from . import _kestrel
from .errors import HealthError
from .results import Result


def override_strings(overrides):
    """``--set`` strings from a list of "key.path=value" strings or a dict
    {key.path: value}. Dict values: str as YAML text (as on the command line),
    bool, None, numbers, lists and dicts as YAML (JSON) values."""
    if overrides is None:
        return []
    if isinstance(overrides, str):
        raise TypeError("overrides: expected a list of 'key.path=value' strings or a dict, found a str "
                        f"({overrides!r}); write [{overrides!r}]")
    if isinstance(overrides, dict):
        out = []
        for key, value in overrides.items():
            if isinstance(value, str):
                text = value
            elif isinstance(value, (bool, type(None), int, float, list, tuple, dict)):
                text = json.dumps(value)
            else:
                raise TypeError(f"overrides[{key!r}]: expected a str, number, bool, None, list or dict, "
                                f"found {type(value).__name__}")
            out.append(f"{key}={text}")
        return out
    out = []
    for item in overrides:
        if not isinstance(item, str) or "=" not in item:
            raise TypeError(f"overrides: expected 'key.path=value', found {item!r}")
        out.append(item)
    return out


class Pipeline:
    """A loaded pipeline: extends merged, overrides applied, every value and
    plugin checked, and (unless check_data=False) checked against its data
    (Session::Prepare), as ``kestrel validate`` does. Raises ConfigError,
    DataError or PluginError.

    file, name, estimator, output_dir (outputs.dir), bodies (names), factors
    ({name: {plugin, topic, bodies, enabled}}), plugins ([(name, file)]),
    resolved_yaml (the tree after extends and overrides).
    """

    def __init__(self, path, overrides=None, check_data=True):
        self.overrides = override_strings(overrides)
        self._p = _kestrel.Pipeline(os.fspath(path), self.overrides, check_data)

    file = property(lambda self: self._p.file)
    name = property(lambda self: self._p.name)
    estimator = property(lambda self: self._p.estimator)
    output_dir = property(lambda self: self._p.output_dir)
    bodies = property(lambda self: self._p.bodies)
    factors = property(lambda self: self._p.factors)
    plugins = property(lambda self: self._p.plugins)
    resolved_yaml = property(lambda self: self._p.resolved_yaml)

    def validate(self):
        """Checks the pipeline against its data again (the files may have changed)."""
        self._p.validate()
        return self

    def run(self, output_dir=None, quiet=False, strict=False):
        """Runs the pipeline into output_dir (None: its outputs.dir, relative to
        the working directory) and returns a Result. The GIL is released while
        it runs. Messages go to logging.getLogger("kestrel") (quiet: only the
        health findings). Raises HealthError (with .result) when the estimate
        diverged, or under strict=True when there are health warnings; Error
        subclasses when the run fails (the folder keeps its previous outputs)."""
        result = Result(self._p.run("" if output_dir is None else os.fspath(output_dir), quiet))
        if result.status == "diverged":
            raise HealthError("the estimate diverged (see the health findings and summary.json's health section); "
                              f"the outputs in {result.output_dir} hold the diverged solution", result)
        if strict and result.findings:
            n = len(result.findings)
            raise HealthError(f"strict: {n} health warning{'' if n == 1 else 's'}: " +
                              "; ".join(f["message"] for f in result.findings), result)
        return result

    def __repr__(self):
        return f"<kestrel.Pipeline {self.name} ({self.file}): bodies {self.bodies}, estimator {self.estimator}>"


def load_pipeline(path, overrides=None, check_data=True):
    """A validated Pipeline from a pipeline YAML file (see Pipeline)."""
    return Pipeline(path, overrides, check_data)


def run(path, overrides=None, output_dir=None, quiet=False, strict=False):
    """load_pipeline(path, overrides).run(output_dir, quiet, strict): what ``kestrel run`` does."""
    return load_pipeline(path, overrides).run(output_dir, quiet=quiet, strict=strict)
