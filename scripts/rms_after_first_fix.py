#!/usr/bin/python3
"""Paired position RMS of experiment variants over the part of each run after
the first position fix (LiDAR detection), against a baseline variant.

A causal estimator cannot know where it is before its first position fix; a
batch smoother can, from the fixes that come later. This separates the two
effects in `kestrel experiment` results (the study scenario's first LiDAR
detection comes 25 s after its start).

  /usr/bin/python3 scripts/rms_after_first_fix.py EXPERIMENT_OUT BASELINE VARIANT [VARIANT ...] \
      [--fix-csv lidar.csv] [--margin 5]

EXPERIMENT_OUT is the experiment's output folder (runs/<variant>/seed_<n>/
states_uav.csv, data/seed_<n>/uav_truth.csv and the fix CSV, as written with
the scenario's output.csv: true). Needs Debian's python3-numpy.
"""
import argparse
import glob
import os
import sys

import numpy as np


def load(path):
    if not os.path.exists(path):
        sys.exit(f"rms_after_first_fix: {path}: no such file")
    return np.genfromtxt(path, delimiter=",", names=True)


def rms_after(states_csv, truth, t_from):
    e = load(states_csv)
    t = e["t"]
    idx = np.clip(np.searchsorted(truth["t"], t - 1e-6), 0, len(truth) - 1)
    d = np.stack([e["px"] - truth["x"][idx], e["py"] - truth["y"][idx], e["pz"] - truth["z"][idx]], 1)
    n = np.linalg.norm(d, axis=1)
    m = t >= t_from
    if not m.any():
        sys.exit(f"rms_after_first_fix: {states_csv}: no state after {t_from:.1f} s")
    return float(np.sqrt(np.mean(n[m] ** 2)))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("baseline")
    ap.add_argument("variants", nargs="+")
    ap.add_argument("--fix-csv", default="lidar.csv", help="the position fixes, in data/seed_<n>/")
    ap.add_argument("--margin", type=float, default=5.0, help="s after the first fix where the comparison starts")
    args = ap.parse_args()
    seeds = sorted(int(p.rsplit("_", 1)[1]) for p in glob.glob(os.path.join(args.out, "runs", args.baseline, "seed_*")))
    if not seeds:
        sys.exit(f"rms_after_first_fix: no runs of '{args.baseline}' in {args.out}/runs")
    print(f"| variant | RMS after the first fix + {args.margin:g} s (m) | / {args.baseline} (paired mean, max) | seeds > 10 % worse |")
    print("|---|---|---|---|")
    base = {}
    for v in [args.baseline] + args.variants:
        r = []
        for s in seeds:
            data = os.path.join(args.out, "data", f"seed_{s}")
            truth = load(os.path.join(data, "uav_truth.csv"))
            t_from = load(os.path.join(data, args.fix_csv))["t"][0] + args.margin
            r.append(rms_after(os.path.join(args.out, "runs", v, f"seed_{s}", "states_uav.csv"), truth, t_from))
        r = np.array(r)
        if v == args.baseline:
            base = r
        ratio = r / base
        print(f"| {v} | {r.mean():.3f} ± {r.std(ddof=1):.3f} | {ratio.mean():.2f} ({ratio.max():.2f}) | {(ratio > 1.1).sum()}/{len(r)} |")


if __name__ == "__main__":
    main()
