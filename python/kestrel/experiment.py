"""Experiments: variants x seeds through the engine's experiment runner, as
``kestrel experiment`` runs them (docs/experiments.md)."""

import os

from . import _kestrel
from .errors import ExperimentError
from .tables import Table

#: The tables an experiment writes, by name: OUT/metrics.csv, OUT/tables/<name>.csv.
_TABLE_FILES = {"metrics": "metrics.csv", "rms": "tables/rms.csv", "max": "tables/max.csv",
                "paired_rms": "tables/paired_rms.csv", "paired_max": "tables/paired_max.csv"}


class ExperimentResult:
    """The outcome of run_experiment; everything is also in ``output_dir``.

    output_dir    the experiment's folder (absolute)
    variants      variant names in the file's order; seeds: the seeds run
    tables        {"rms", "max"} and, with compare.baseline, {"paired_rms",
                  "paired_max"}: Table objects (the CSV under OUT/tables/:
                  .records is a list of dicts, .to_pandas() a DataFrame)
    metrics       Table of OUT/metrics.csv (one row per run)
    failures      one line per failed simulation or run ([] when all succeeded)
    rms_markdown  OUT/tables/rms.md (what ``kestrel experiment`` prints)
    """

    def __init__(self, raw):
        self.output_dir = raw["output_dir"]
        self.variants = list(raw["variants"])
        self.seeds = list(raw["seeds"])
        self.failures = list(raw["failures"])
        self.rms_markdown = raw["rms_markdown"]
        self.figures_note = raw["figures_note"]
        self.timing_note = raw["timing_note"]
        tables = {name: Table(name, text, os.path.join(self.output_dir, _TABLE_FILES[name]))
                  for name, text in raw["csv"].items()}
        self.metrics = tables.pop("metrics")
        self.tables = tables

    @property
    def ok(self):
        """True when every simulation and run succeeded."""
        return not self.failures

    def table(self, name):
        """One table by name ("rms", "max", "paired_rms", "paired_max", "metrics")."""
        if name == "metrics":
            return self.metrics
        if name not in self.tables:
            raise KeyError(f"no table {name!r} (this experiment has {', '.join(sorted(self.tables))}"
                           + ("; the paired tables need compare.baseline" if name.startswith("paired") else "") + ")")
        return self.tables[name]

    def to_pandas(self, name="rms"):
        """Table `name` as a pandas.DataFrame (ImportError when pandas is not installed)."""
        return self.table(name).to_pandas()

    def __repr__(self):
        return (f"<kestrel.ExperimentResult {len(self.variants)} variants x {len(self.seeds)} seeds, "
                f"{len(self.failures)} failures, in {self.output_dir}>")


def run_experiment(path, output_dir=None, seeds=None, jobs=None, quiet=False, check=False,
                   backend=None, partition=None, max_parallel=None, runs_per_task=None):
    """Runs an experiment file as ``kestrel experiment`` does: simulates each
    seed, runs every variant on every seed (each run a ``kestrel run``
    process, `jobs` at a time; default: the number of cores), resumes what an
    earlier call left in output_dir (default results/<name>), writes the
    tables (and figures). seeds=N runs seeds 1..N instead of the file's seeds
    (simulated scenarios). quiet: no progress on stderr. backend, partition,
    max_parallel, runs_per_task: as the command's options (Slurm).

    Returns an ExperimentResult. Failed runs are in .failures; with check=True
    they raise ExperimentError instead. Configuration problems raise
    ConfigError / Error. The GIL is released while the experiment runs."""
    def positive(name, value):
        if value is None:
            return 0
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise ValueError(f"{name}: expected a positive integer, found {value!r}")
        return value

    raw = _kestrel.run_experiment(
        os.fspath(path), "" if output_dir is None else os.fspath(output_dir), positive("seeds", seeds),
        positive("jobs", jobs), bool(quiet), backend or "", partition or "",
        positive("max_parallel", max_parallel), positive("runs_per_task", runs_per_task))
    result = ExperimentResult(raw)
    if check and result.failures:
        raise ExperimentError(f"{len(result.failures)} failed: " + "; ".join(result.failures), result)
    return result
