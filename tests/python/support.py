"""Shared helpers of the Python module's tests: paths from the environment
(python/CMakeLists.txt sets them), simulated data, the run files parsed."""

import contextlib
import csv
import math
import os
import subprocess
import sys
import tempfile
import unittest

SOURCE_DIR = os.environ.get("KESTREL_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
KESTREL_BIN = os.environ.get("KESTREL_BIN", "")
FIGURE8_SIM = os.environ.get("KESTREL_FIGURE8_SIM_BIN", "")
UAV_UGV_SIM = os.environ.get("KESTREL_UAV_UGV_SIM_BIN", "")
FIGURE8 = os.path.join(SOURCE_DIR, "examples", "figure8", "pipeline.yaml")

_figure8_data = None


def figure8_data():
    """The figure-of-eight data (kestrel-figure8-sim --seed 1), simulated once per process."""
    global _figure8_data
    if _figure8_data is None:
        if not FIGURE8_SIM:
            raise unittest.SkipTest("KESTREL_FIGURE8_SIM_BIN not set (run through ctest)")
        _figure8_data = tempfile.mkdtemp(prefix="kestrel_py_figure8_")
        subprocess.run([FIGURE8_SIM, "--seed", "1", "-o", _figure8_data], check=True,
                       stdout=subprocess.DEVNULL)
    return _figure8_data


def format_seconds(t_ns):
    """FormatSeconds (engine/src/core/time.cpp): seconds with nine decimals."""
    sign = "-" if t_ns < 0 else ""
    a = abs(int(t_ns))
    return f"{sign}{a // 10**9}.{a % 10**9:09d}"


def format_number(v):
    """The files' number format (%.9g)."""
    return "nan" if math.isnan(v) else "%.9g" % v


def same_number(text, v):
    if text in ("nan", "-nan"):
        return math.isnan(v)
    return text == format_number(v)


def read_rows(path, delimiter=" "):
    with open(path, newline="") as f:
        return [r for r in csv.reader(f, delimiter=delimiter) if r]


@contextlib.contextmanager
def without_pandas():
    """`import pandas` raises ImportError inside, whether or not pandas is installed."""
    saved = sys.modules.get("pandas")
    sys.modules["pandas"] = None
    try:
        yield
    finally:
        if saved is None:
            del sys.modules["pandas"]
        else:
            sys.modules["pandas"] = saved
