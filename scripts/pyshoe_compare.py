#!/usr/bin/python3
"""A Kestrel run on a PyShoe VICON trial, measured as PyShoe measures its own.

PyShoe (utiasSTARS/pyshoe, ins_tools/util.py) scores a trial by moving both
tracks to start at the origin, rotating the estimate about the vertical so that
its heading matches the Vicon's where the estimate has first travelled 0.8 m,
and averaging, over the samples, the RMS over the axes (2-D: x, y; 3-D: x, y,
z). This script computes that figure for a run's states_<body>.csv (z flipped:
Kestrel's pipeline is NED, the Vicon z-up), beside the trial's stored
trial_error, and optionally plots the run's SE(3)-aligned track over the Vicon's
(the alignment summary.json states).

  /usr/bin/python3 scripts/pyshoe_compare.py RUN_DIR TRIAL.mat [--body foot] [-o fig.png] [--label L]

Needs Debian's python3-numpy and python3-scipy (and python3-matplotlib for -o).
"""
import argparse
import json
import os
import sys

import numpy as np
import scipy.io as sio
from scipy.spatial.transform import Rotation


def pyshoe_armse(est, vicon):
    a = est - est[0]
    b = vicon - vicon[0]
    travelled = np.sqrt(np.cumsum(np.diff(a[:, 0])) ** 2 + np.cumsum(np.diff(a[:, 1])) ** 2)
    far = np.where(travelled >= 0.8)[0]
    k = far[0] if far.size else min(300, len(a) - 1)
    u = np.array([a[k, 0], a[k, 1], 0.0])
    v = np.array([b[k, 0], b[k, 1], 0.0])
    c = min(1.0, u.dot(v) / (np.linalg.norm(u) * np.linalg.norm(v)))
    angle = np.sign(np.cross(u, v)[2]) * np.arccos(c)
    rz = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    r = np.hstack([(rz @ a[:, :2].T).T, a[:, 2:]])
    return {d: float(np.mean(np.sqrt(np.mean((r[:, :d] - b[:, :d]) ** 2, axis=1)))) for d in (2, 3)}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("mat")
    ap.add_argument("--body", default="foot")
    ap.add_argument("-o", "--output")
    ap.add_argument("--label", default="Kestrel")
    args = ap.parse_args()
    states = os.path.join(args.run, f"states_{args.body}.csv")
    if not os.path.exists(states):
        sys.exit(f"pyshoe_compare: {states}: no such file (outputs.trajectory must include csv)")
    x = np.genfromtxt(states, delimiter=",", names=True)
    d = sio.loadmat(args.mat)
    ts, gt = d["ts"].ravel(), d["gt"]
    est = np.stack([x["px"], x["py"], -x["pz"]], 1)
    vicon = np.stack([np.interp(x["t"], ts, gt[:, k]) for k in range(3)], 1)
    armse = pyshoe_armse(est, vicon)
    stored = d["trial_error"].ravel() if "trial_error" in d else []
    print(f"{os.path.basename(args.mat)}: PyShoe's metric on the run: 2-D {armse[2]:.3f} m, 3-D {armse[3]:.3f} m"
          + (f"; PyShoe's stored trial_error (shoe, ared, amvd, mbgtd, vicon): {', '.join(f'{e:.3f}' for e in stored)}"
             if len(stored) else ""))
    if not args.output:
        return
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    summary = json.load(open(os.path.join(args.run, "summary.json")))
    al = summary["bodies"][args.body]["metrics"].get("alignment_transform")
    p = np.stack([x["px"], x["py"], x["pz"]], 1)
    if al:
        rot = Rotation.from_euler("ZYX", al["rotation_rpy_deg"][::-1], degrees=True).as_matrix()
        p = al["scale"] * (rot @ p.T).T + np.array(al["translation_m"])
    fig, ax = plt.subplots(1, 2, figsize=(10, 4.5))
    ax[0].plot(gt[:, 0], gt[:, 1], "k-", lw=1, label="Vicon")
    ax[0].plot(p[:, 0], p[:, 1], "C0-", lw=1, label=f"{args.label} (SE(3)-aligned)")
    ax[0].set_aspect("equal")
    ax[0].set_xlabel("x [m]")
    ax[0].set_ylabel("y [m]")
    ax[0].legend(loc="best", fontsize=8)
    e = np.linalg.norm(p - vicon, axis=1)
    ax[1].plot(x["t"], e, "C0-", lw=1)
    ax[1].set_xlabel("t [s]")
    ax[1].set_ylabel("position error after alignment [m]")
    ax[1].set_title(f"3-D RMS {np.sqrt(np.mean(e ** 2)):.3f} m", fontsize=9)
    fig.tight_layout()
    fig.savefig(args.output, dpi=110)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
