#!/usr/bin/python3
"""NEES of the newest-state estimate over time, from fixed-lag runs.

Reads states_<body>.realtime.csv (written by `kestrel run` with
estimator: {type: fixed_lag, covariance: true} and a truth topic) and plots
its `nees` column against time, with the two-sided 95 % band of a chi-square
variable of the NEES dimension and a 10 s running mean. One panel per run.

  /usr/bin/python3 scripts/plot_nees.py -o docs/figures/nees.png \
      --dim 6 RUN_DIR[:LABEL] [RUN_DIR[:LABEL] ...]

Needs Debian's python3-matplotlib, python3-numpy and python3-scipy.
"""
import argparse
import os
import sys

import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
from scipy.stats import chi2


def read(run_dir, body):
    path = os.path.join(run_dir, f"states_{body}.realtime.csv")
    if not os.path.exists(path):
        sys.exit(f"plot_nees: {path}: no such file (a fixed-lag run with estimator.covariance: true?)")
    data = np.genfromtxt(path, delimiter=",", names=True)
    if "nees" not in data.dtype.names:
        sys.exit(f"plot_nees: {path}: no nees column (the run needs a truth topic and estimator.covariance: true)")
    ok = np.isfinite(data["nees"])
    return data["t"][ok], data["nees"][ok]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="run folder, optionally :label")
    ap.add_argument("-o", "--output", required=True, help="PNG file")
    ap.add_argument("--body", default="uav")
    ap.add_argument("--dim", type=int, default=6, help="NEES dimension (6: attitude + position)")
    args = ap.parse_args()
    lo, hi = chi2.ppf(0.025, args.dim), chi2.ppf(0.975, args.dim)
    fig, axes = plt.subplots(len(args.runs), 1, figsize=(9, 2.8 * len(args.runs)), squeeze=False)
    for ax, spec in zip(axes[:, 0], args.runs):
        run_dir, _, label = spec.partition(":")
        t, nees = read(run_dir, args.body)
        t = t - t[0]
        dt = np.median(np.diff(t)) if len(t) > 1 else 1.0
        k = max(1, int(round(10.0 / dt)))
        running = np.convolve(nees, np.ones(k) / k, mode="same")
        ax.semilogy(t, nees, ".", ms=2, color="0.6", label="NEES of the newest state")
        ax.semilogy(t, running, "-", color="C0", label="10 s running mean")
        ax.axhline(args.dim, color="k", lw=0.8, label=f"dimension {args.dim}")
        ax.axhspan(lo, hi, color="C2", alpha=0.15, label="95 % band of one sample")
        inside = np.mean((nees >= lo) & (nees <= hi))
        ax.set_title(f"{label or run_dir}: mean {np.mean(nees):.2f} ({np.mean(nees) / args.dim:.2f} x dim), "
                     f"{100 * inside:.0f} % of samples in the band", fontsize=9)
        ax.set_xlabel("time since the first state (s)")
        ax.set_ylabel("NEES")
    axes[0, 0].legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    fig.savefig(args.output, dpi=110)
    print(args.output)


if __name__ == "__main__":
    main()
