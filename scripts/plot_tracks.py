#!/usr/bin/python3
"""Horizontal tracks and heading of several runs of one body, for docs/datasets.md.

Reads states_<body>.csv of each run folder (kestrel run ... -o RUN) and plots
x-y tracks (one panel) and yaw against time (another), optionally a target point
(e.g. a peer's final position) with its tolerance circle. Prints, for every run
after the first, the yaw difference to the first run and a rigid 2-D fit of the
first run's track onto it (rotation, residual RMS).

  /usr/bin/python3 scripts/plot_tracks.py -o docs/figures/x.png --body husky \
      --target -40.0454 -76.9988 1.0452 RUN_DIR[:LABEL] [RUN_DIR[:LABEL] ...]

Needs Debian's python3-matplotlib and python3-numpy.
"""
import argparse
import os
import sys

import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def read(run_dir, body):
    path = os.path.join(run_dir, f"states_{body}.csv")
    if not os.path.exists(path):
        sys.exit(f"plot_tracks: {path}: no such file (outputs.trajectory must include csv)")
    a = np.genfromtxt(path, delimiter=",", names=True)
    q = np.stack([a["qx"], a["qy"], a["qz"], a["qw"]], 1)
    yaw = np.arctan2(2 * (q[:, 3] * q[:, 2] + q[:, 0] * q[:, 1]), 1 - 2 * (q[:, 1] ** 2 + q[:, 2] ** 2))
    return a["t"], np.stack([a["px"], a["py"], a["pz"]], 1), yaw


def rigid_fit(a, b):
    """Rotation (deg) and residual RMS (m) of the best rigid 2-D fit of track a onto b."""
    A = a - a.mean(0)
    B = b - b.mean(0)
    U, _, Vt = np.linalg.svd(A.T @ B)
    R = Vt.T @ U.T
    if np.linalg.det(R) < 0:
        Vt[-1] *= -1
        R = Vt.T @ U.T
    res = B - (R @ A.T).T
    return np.degrees(np.arctan2(R[1, 0], R[0, 0])), np.sqrt((res ** 2).sum(1).mean())


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="run folder, optionally :label")
    ap.add_argument("-o", "--output", required=True, help="PNG file")
    ap.add_argument("--body", required=True)
    ap.add_argument("--target", nargs=3, type=float, metavar=("X", "Y", "TOL"), help="a final position to mark")
    args = ap.parse_args()
    runs = []
    for r in args.runs:
        d, _, label = r.partition(":")
        runs.append((label or os.path.basename(d.rstrip("/")), *read(d, args.body)))
    fig, (ax, ay) = plt.subplots(1, 2, figsize=(12, 5))
    t0 = runs[0][1][0]
    for label, t, p, yaw in runs:
        ax.plot(p[:, 0], p[:, 1], label=label)
        ax.plot(p[-1, 0], p[-1, 1], "o", color=ax.lines[-1].get_color())
        ay.plot(t - t0, np.degrees(np.unwrap(yaw)), label=label)
        print(f"{label}: final position {p[-1, 0]:.2f} {p[-1, 1]:.2f} {p[-1, 2]:.2f} m")
    if args.target:
        x, y, tol = args.target
        ax.plot(x, y, "k+", markersize=12, label="peer's target")
        ax.add_patch(plt.Circle((x, y), tol, fill=False, color="k", linestyle="--"))
        for label, t, p, yaw in runs:
            print(f"{label}: horizontal distance to the target {np.hypot(p[-1, 0] - x, p[-1, 1] - y):.2f} m")
    label0, t_0, p_0, yaw_0 = runs[0]
    for label, t, p, yaw in runs[1:]:
        if len(t) != len(t_0) or np.max(np.abs(t - t_0)) > 1e-6:
            continue
        d = np.degrees(np.angle(np.exp(1j * (yaw - yaw_0))))
        rot, rms = rigid_fit(p_0[:, :2], p[:, :2])
        print(f"{label} - {label0}: yaw difference mean {d.mean():.1f} deg, std {d.std():.1f}, "
              f"first {d[0]:.1f}, last {d[-1]:.1f}; rigid fit of {label0}'s track onto it: rotation {rot:.1f} deg, "
              f"residual RMS {rms:.2f} m")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    ay.set_xlabel("time (s)")
    ay.set_ylabel("yaw (deg, unwrapped)")
    ay.legend(fontsize=8)
    ay.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.output, dpi=110)


if __name__ == "__main__":
    main()
