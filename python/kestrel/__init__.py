"""Kestrel from Python: run pipelines and experiments with the engine's own
code (the compiled kestrel._kestrel), results as numpy arrays and dicts.

    import kestrel
    p = kestrel.load_pipeline("examples/figure8/pipeline.yaml", {"factors.position.sigma": 0.2})
    r = p.run("results/sigma02")
    r["uav"].trajectory.position      # (N,3) numpy array
    r.summary["bodies"]["uav"]["metrics"]["position_m"]["3d"]["rms"]

    e = kestrel.run_experiment("configs/paper/experiment.yaml", seeds=2)
    e.tables["rms"].records           # list of dicts (e.to_pandas("rms") with pandas)

See docs/python.md.
"""

from . import _kestrel
from .errors import (ConfigError, DataError, Diagnostic, Error, ExperimentError, HealthError,
                     PluginError)
from .experiment import ExperimentResult, run_experiment
from .pipeline import Pipeline, load_pipeline, run
from .results import SIGMA_COLUMNS, STATE_COLUMNS, BodyResult, Result, Trajectory
from .tables import Table

__version__ = _kestrel.__version__


def plugin_search_path():
    """The folders searched for plugins, in order: $KESTREL_PLUGIN_PATH, then
    the bundled plugins beside the engine library (a pipeline's plugin_paths
    come first)."""
    return _kestrel.plugin_search_path()


def engine_library():
    """The engine library (libkestrel.so) this module uses."""
    return _kestrel.engine_library()


def kestrel_command():
    """The kestrel command beside the engine (the experiments' runs run it)."""
    return _kestrel.kestrel_command()


__all__ = [
    "BodyResult", "ConfigError", "DataError", "Diagnostic", "Error", "ExperimentError",
    "ExperimentResult", "HealthError", "Pipeline", "PluginError", "Result", "SIGMA_COLUMNS",
    "STATE_COLUMNS", "Table", "Trajectory", "engine_library", "kestrel_command", "load_pipeline",
    "plugin_search_path", "run", "run_experiment",
]
