#!/usr/bin/python3
"""Errors of a run inside a time window (an outage) and over the whole path, against a truth CSV.

Reads states_<body>.csv (smoothed) and states_<body>.realtime.csv (fixed-lag runs: each state as
estimated when it was the newest, i.e. inertial dead reckoning through an outage) of a run folder,
and a truth CSV with a time column and three position columns, and prints per-axis and 3D RMS and
max inside [from, to) (seconds after the truth's first sample) and over the whole path.

  /usr/bin/python3 scripts/outage_errors.py RUN_DIR --body drone --truth GT.csv \\
      --columns East North Down --signs 1 1 -1 --window 8 16

Needs Debian's python3-numpy.
"""
import argparse
import os
import sys

import numpy as np


def stats(e):
    if len(e) == 0:
        return None
    n = np.linalg.norm(e, axis=1)
    return {"x": (np.sqrt(np.mean(e[:, 0] ** 2)), np.max(np.abs(e[:, 0]))),
            "y": (np.sqrt(np.mean(e[:, 1] ** 2)), np.max(np.abs(e[:, 1]))),
            "z": (np.sqrt(np.mean(e[:, 2] ** 2)), np.max(np.abs(e[:, 2]))),
            "3d": (np.sqrt(np.mean(n ** 2)), np.max(n))}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("--body", required=True)
    ap.add_argument("--truth", required=True)
    ap.add_argument("--time", default="time")
    ap.add_argument("--columns", nargs=3, required=True)
    ap.add_argument("--signs", nargs=3, type=float, default=[1, 1, 1])
    ap.add_argument("--window", nargs=2, type=float, required=True, metavar=("FROM", "TO"))
    args = ap.parse_args()
    g = np.genfromtxt(args.truth, delimiter=",", names=True)
    names = {n.lower(): n for n in g.dtype.names}
    tg = g[names[args.time.lower()]]
    pg = np.stack([s * g[names[c.lower()]] for c, s in zip(args.columns, args.signs)], 1)
    for kind in ("", ".realtime"):
        path = os.path.join(args.run, f"states_{args.body}{kind}.csv")
        if not os.path.exists(path):
            continue
        a = np.genfromtxt(path, delimiter=",", names=True)
        t = a["t"]
        inside = (t >= tg[0]) & (t <= tg[-1])
        t = t[inside]
        p = np.stack([a["px"], a["py"], a["pz"]], 1)[inside]
        truth = np.stack([np.interp(t, tg, pg[:, k]) for k in range(3)], 1)
        e = p - truth
        w = (t - tg[0] >= args.window[0]) & (t - tg[0] < args.window[1])
        for label, sel in (("window", w), ("path", np.ones_like(w))):
            s = stats(e[sel])
            if s:
                print(f"{kind or 'smoothed'} {label}: " + ", ".join(f"{k} rms {v[0]:.3f} max {v[1]:.3f}" for k, v in s.items()))


if __name__ == "__main__":
    sys.exit(main())
