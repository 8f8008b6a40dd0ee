#!/usr/bin/python3
"""Figures for a Kestrel experiment folder (the layout of `kestrel experiment`).

  kestrel_figures.py EXP [--variants a,b,...] [--seed N] [--frame ned|enu]

EXP layout:
  EXP/data/seed_<n>/uav_truth.csv         t,x,y,z,qx,qy,qz,qw (ENU world)
  EXP/data/seed_<n>/hover_windows.csv     t_start,t_end
  EXP/runs/<variant>/seed_<n>/states_uav.csv, summary.json
  EXP/variants.txt                        optional: the variants' order, one a line
  EXP/figures/                            written here (PNG and PDF)

For the chosen seed (default: the smallest present) and each variant:
  position_<variant>      N, E, D (or x, y, z) estimate vs truth
  attitude_<variant>      roll, pitch, yaw estimate vs truth, and their errors
  trajectory3d_<variant>  3D estimate vs truth
  error_<variant>         3D position error, hover windows shaded
and once, over all seeds present:
  rms_per_variant         3D position RMS per variant, mean +- std
and, when EXP/sweeps.json lists sweeps (the experiment file's `sweep:`), per
sweep and swept key (EXP/metrics.csv):
  sweep_<sweep>_<key>     each RMS column (N, E, D, 3D, roll, pitch, yaw)
                          against the key's values: mean over seeds, +- std,
                          the seeds as dots; one line per value of the other
                          keys (a log axis for a log range)
The grid points of sweeps get no per-run figures and are left out of
rms_per_variant unless --variants names them.

Frames: with --frame ned (the default) positions are N = y, E = x, D = -z of
the ENU world, and attitude is that of an FRD body in NED (R_NB = T R_WB F,
T = ENU->NED, F = FLU->FRD), i.e. roll unchanged, pitch negated, yaw = 90 deg
- yaw_ENU. With --frame enu the world and body are as estimated (ENU, FLU).
Euler angles: R = Rz(yaw) Ry(pitch) Rx(roll). Truth is interpolated to the
estimate's stamps: linearly for position, by slerp for attitude.

Run folders without states or summary (crashed runs) are skipped with a
warning. Exit status: 0 on success, 1 if EXP has no usable runs, 2 on usage
errors.
"""
import argparse
import json
import math
import os
import re
import sys

import matplotlib
matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402
import numpy as np  # noqa: E402

BODY = "uav"
SEED_DIR = re.compile(r"^seed_(\d+)$")

# ENU -> NED world (N = y, E = x, D = -z) and FLU -> FRD body.
ENU_TO_NED = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
FLU_TO_FRD = np.diag([1.0, -1.0, -1.0])


def warn(msg):
    print(f"kestrel_figures: warning: {msg}", file=sys.stderr)


def fail(msg, code=1):
    print(f"kestrel_figures: error: {msg}", file=sys.stderr)
    sys.exit(code)


# ---------------------------------------------------------------- reading


def read_csv(path, required):
    """Columns of a CSV with a header line, as a dict of float arrays.
    Raises ValueError when the file is empty, malformed or lacks a column."""
    with open(path, newline="") as f:
        header = f.readline().strip()
        if not header:
            raise ValueError(f"{os.path.basename(path)}: empty file")
        names = [h.strip() for h in header.split(",")]
        missing = [c for c in required if c not in names]
        if missing:
            raise ValueError(f"{os.path.basename(path)}: missing column(s) {', '.join(missing)}")
        lines = [ln for ln in f if ln.strip()]
    if not lines:
        raise ValueError(f"{os.path.basename(path)}: no data rows")
    try:
        data = np.loadtxt(lines, delimiter=",", ndmin=2)
    except ValueError as e:  # a row cut short (a run that crashed while writing), text, ...
        raise ValueError(f"{os.path.basename(path)}: malformed ({e})") from None
    if data.shape[1] != len(names):
        raise ValueError(f"{os.path.basename(path)}: {data.shape[1]} values a row, "
                         f"header has {len(names)}")
    cols = {n: data[:, i] for i, n in enumerate(names)}
    order = np.argsort(cols["t"], kind="stable")
    return {n: v[order] for n, v in cols.items()}


def seed_dirs(folder):
    """{seed number: path} of the seed_<n> folders in folder."""
    out = {}
    if os.path.isdir(folder):
        for name in os.listdir(folder):
            m = SEED_DIR.match(name)
            if m and os.path.isdir(os.path.join(folder, name)):
                out[int(m.group(1))] = os.path.join(folder, name)
    return out


def variant_order(exp, present):
    listed = []
    vfile = os.path.join(exp, "variants.txt")
    if os.path.isfile(vfile):
        with open(vfile) as f:
            for line in f:
                v = line.split("#", 1)[0].strip()
                if v and v not in listed:
                    listed.append(v)
        for v in listed:
            if v not in present:
                warn(f"variants.txt lists '{v}', which has no folder in runs/")
        extra = [v for v in present if v not in listed]
        if extra:
            warn(f"variants not in variants.txt, appended: {', '.join(extra)}")
        return [v for v in listed if v in present] + extra
    return list(present)


def rms_3d(summary_path):
    with open(summary_path) as f:
        s = json.load(f)
    v = float(s["bodies"][BODY]["metrics"]["position_m"]["3d"]["rms"])
    if not math.isfinite(v):
        raise ValueError(f"non-finite rms {v}")
    return v


def truth_dir(exp, seed, run_dir):
    """The run's data folder: the `data` of its provenance.json (a variant
    that sets scenario keys has data of its own), else EXP/data/seed_<n>,
    else data.dir of the run's pipeline.resolved.yaml."""
    try:
        with open(os.path.join(run_dir, "provenance.json")) as f:
            own = json.load(f).get("data")
        if own and os.path.isfile(os.path.join(own, f"{BODY}_truth.csv")):
            return own
    except (OSError, ValueError):
        pass
    d = os.path.join(exp, "data", f"seed_{seed}")
    if os.path.isfile(os.path.join(d, f"{BODY}_truth.csv")):
        return d
    resolved = os.path.join(run_dir, "pipeline.resolved.yaml")
    if os.path.isfile(resolved):
        try:
            import yaml
            with open(resolved) as f:
                alt = yaml.safe_load(f)["data"]["dir"]
            if os.path.isfile(os.path.join(alt, f"{BODY}_truth.csv")):
                return alt
        except Exception:  # noqa: BLE001 - only a fallback
            pass
    return d


# ---------------------------------------------------------------- maths


def quat_to_rot(q):
    """(N,4) quaternions x,y,z,w -> (N,3,3) rotation matrices."""
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    x, y, z, w = q.T
    R = np.empty((len(q), 3, 3))
    R[:, 0, 0] = 1 - 2 * (y * y + z * z)
    R[:, 0, 1] = 2 * (x * y - z * w)
    R[:, 0, 2] = 2 * (x * z + y * w)
    R[:, 1, 0] = 2 * (x * y + z * w)
    R[:, 1, 1] = 1 - 2 * (x * x + z * z)
    R[:, 1, 2] = 2 * (y * z - x * w)
    R[:, 2, 0] = 2 * (x * z - y * w)
    R[:, 2, 1] = 2 * (y * z + x * w)
    R[:, 2, 2] = 1 - 2 * (x * x + y * y)
    return R


def euler_zyx(R):
    """Roll, pitch, yaw (rad) with R = Rz(yaw) Ry(pitch) Rx(roll)."""
    roll = np.arctan2(R[:, 2, 1], R[:, 2, 2])
    pitch = -np.arcsin(np.clip(R[:, 2, 0], -1.0, 1.0))
    yaw = np.arctan2(R[:, 1, 0], R[:, 0, 0])
    return roll, pitch, yaw


def wrap(a):
    """Angles to [-pi, pi)."""
    return (a + np.pi) % (2 * np.pi) - np.pi


def slerp(t_src, q_src, t):
    """Quaternions (x,y,z,w) at times t, by slerp between the samples of
    q_src (t_src ascending, t within [t_src[0], t_src[-1]])."""
    q_src = q_src / np.linalg.norm(q_src, axis=1, keepdims=True)
    i = np.clip(np.searchsorted(t_src, t, side="right") - 1, 0, len(t_src) - 2)
    dt = t_src[i + 1] - t_src[i]
    u = np.where(dt > 0, (t - t_src[i]) / np.where(dt > 0, dt, 1.0), 0.0)
    u = np.clip(u, 0.0, 1.0)[:, None]
    q0, q1 = q_src[i], q_src[i + 1]
    d = np.sum(q0 * q1, axis=1)
    q1 = np.where(d[:, None] < 0, -q1, q1)  # the shorter arc
    d = np.abs(d)[:, None]
    theta = np.arccos(np.clip(d, -1.0, 1.0))
    s = np.sin(theta)
    small = s < 1e-9
    s_safe = np.where(small, 1.0, s)
    w0 = np.where(small, 1.0 - u, np.sin((1.0 - u) * theta) / s_safe)
    w1 = np.where(small, u, np.sin(u * theta) / s_safe)
    q = w0 * q0 + w1 * q1
    return q / np.linalg.norm(q, axis=1, keepdims=True)


class Frame:
    def __init__(self, name):
        self.name = name
        if name == "ned":
            self.axes = ["N", "E", "D"]
            self.help = ["N = y_ENU", "E = x_ENU", "D = -z_ENU"]
            self.world_desc = "NED world, FRD body"
        else:
            self.axes = ["x", "y", "z"]
            self.help = ["x: east", "y: north", "z: up"]
            self.world_desc = "ENU world, FLU body"

    def pos(self, xyz):
        return xyz @ ENU_TO_NED.T if self.name == "ned" else xyz

    def rot(self, R):
        return ENU_TO_NED @ R @ FLU_TO_FRD if self.name == "ned" else R


# ---------------------------------------------------------------- one run


class Run:
    """An estimate with truth interpolated to its stamps, in the chosen frame."""

    def __init__(self, variant, seed, run_dir, exp, frame):
        self.variant, self.seed = variant, seed
        st = read_csv(os.path.join(run_dir, f"states_{BODY}.csv"),
                      ["t", "px", "py", "pz", "qx", "qy", "qz", "qw"])
        ddir = truth_dir(exp, seed, run_dir)
        if not os.path.isfile(os.path.join(ddir, f"{BODY}_truth.csv")):
            raise ValueError(f"no {BODY}_truth.csv in {ddir}: the figures read truth from the CSV layout "
                             "(a scenario that writes only a bag: add output.csv: true to the scenario's set:)")
        tr = read_csv(os.path.join(ddir, f"{BODY}_truth.csv"),
                      ["t", "x", "y", "z", "qx", "qy", "qz", "qw"])
        if len(tr["t"]) < 2:
            raise ValueError("truth has fewer than 2 samples")
        t = st["t"]
        inside = (t >= tr["t"][0]) & (t <= tr["t"][-1])
        if not inside.all():
            warn(f"{variant}/seed_{seed}: {np.count_nonzero(~inside)} state(s) "
                 "outside the truth's time span, left out")
        if np.count_nonzero(inside) < 2:
            raise ValueError("fewer than 2 states within the truth's time span")
        t = t[inside]
        self.t0 = st["t"][0]  # "s from the first state"
        self.t = t - self.t0
        p_est = np.column_stack([st["px"], st["py"], st["pz"]])[inside]
        p_tru = np.column_stack([np.interp(t, tr["t"], tr[c]) for c in ("x", "y", "z")])
        q_est = np.column_stack([st[c] for c in ("qx", "qy", "qz", "qw")])[inside]
        q_tru = slerp(tr["t"], np.column_stack([tr[c] for c in ("qx", "qy", "qz", "qw")]), t)

        self.p_est, self.p_tru = frame.pos(p_est), frame.pos(p_tru)
        self.err3d = np.linalg.norm(p_est - p_tru, axis=1)
        self.e_est = np.column_stack(euler_zyx(frame.rot(quat_to_rot(q_est))))
        self.e_tru = np.column_stack(euler_zyx(frame.rot(quat_to_rot(q_tru))))
        self.e_err = wrap(self.e_est - self.e_tru)

        self.hover = []
        hfile = os.path.join(ddir, "hover_windows.csv")
        if os.path.isfile(hfile):
            try:
                with open(hfile) as f:
                    f.readline()
                    rows = np.loadtxt(f, delimiter=",", ndmin=2)
                self.hover = [(a - self.t0, b - self.t0) for a, b in rows[:, :2]]
            except Exception as e:  # noqa: BLE001
                warn(f"{hfile}: {e}; no hover windows shaded")
        else:
            warn(f"{hfile} not found; no hover windows shaded")


# ---------------------------------------------------------------- figures


class Writer:
    def __init__(self, outdir):
        self.outdir = outdir
        self.written = []
        os.makedirs(outdir, exist_ok=True)

    def save(self, fig, name):
        for ext in ("png", "pdf"):
            path = os.path.join(self.outdir, f"{name}.{ext}")
            fig.savefig(path, dpi=150)
            self.written.append(path)
        plt.close(fig)


def fig_position(run, frame, w):
    fig, axs = plt.subplots(3, 1, sharex=True, figsize=(9, 7), constrained_layout=True)
    for k, ax in enumerate(axs):
        ax.plot(run.t, run.p_tru[:, k], color="k", lw=1.2, label="truth")
        ax.plot(run.t, run.p_est[:, k], color="tab:blue", lw=1.0, ls="--", label="estimate")
        ax.set_ylabel(f"{frame.axes[k]} (m)\n[{frame.help[k]}]")
        ax.grid(True, alpha=0.3)
    axs[0].legend(loc="best", fontsize="small")
    axs[-1].set_xlabel("time from the first state (s)")
    fig.suptitle(f"Position, {run.variant}, seed {run.seed} ({frame.world_desc})")
    w.save(fig, f"position_{run.variant}")


def fig_attitude(run, frame, w):
    names = ["roll", "pitch", "yaw"]
    fig, axs = plt.subplots(3, 2, sharex=True, figsize=(12, 7), constrained_layout=True)
    deg = np.degrees
    for k in range(3):
        ax = axs[k, 0]
        tru, est = run.e_tru[:, k], run.e_est[:, k]
        if k == 2:  # yaw: unwrapped, the estimate drawn as truth + wrapped error
            tru = np.unwrap(tru)
            est = tru + run.e_err[:, k]
        ax.plot(run.t, deg(tru), color="k", lw=1.2, label="truth")
        ax.plot(run.t, deg(est), color="tab:blue", lw=1.0, ls="--", label="estimate")
        ax.set_ylabel(f"{names[k]} (deg)" + ("\n(unwrapped)" if k == 2 else ""))
        ax.grid(True, alpha=0.3)
        ax = axs[k, 1]
        ax.plot(run.t, deg(run.e_err[:, k]), color="tab:red", lw=1.0)
        ax.axhline(0.0, color="k", lw=0.6)
        rms = deg(np.sqrt(np.mean(run.e_err[:, k] ** 2)))
        ax.set_ylabel(f"{names[k]} error (deg)" + ("\n(wrapped)" if k == 2 else ""))
        ax.text(0.01, 0.95, f"RMS {rms:.3g} deg", transform=ax.transAxes, va="top",
                fontsize="small", bbox=dict(facecolor="white", alpha=0.7, lw=0))
        ax.grid(True, alpha=0.3)
    axs[0, 0].legend(loc="best", fontsize="small")
    axs[0, 0].set_title("estimate vs truth")
    axs[0, 1].set_title("estimate − truth")
    for ax in axs[-1]:
        ax.set_xlabel("time from the first state (s)")
    fig.suptitle(f"Attitude, {run.variant}, seed {run.seed} "
                 f"({frame.world_desc}; R = Rz(yaw) Ry(pitch) Rx(roll))")
    w.save(fig, f"attitude_{run.variant}")


def fig_trajectory3d(run, frame, w):
    fig = plt.figure(figsize=(8, 7))
    ax = fig.add_axes([0.0, 0.0, 0.92, 0.95], projection="3d")
    # east and north on the plot's x and y, so the picture is upright in both frames
    if frame.name == "ned":
        order, lab = (1, 0, 2), ("E (m)", "N (m)", "D (m, down; inverted)")
    else:
        order, lab = (0, 1, 2), ("x (m, east)", "y (m, north)", "z (m, up)")
    for p, style, name in ((run.p_tru, dict(color="k", lw=1.2), "truth"),
                           (run.p_est, dict(color="tab:blue", lw=1.0, ls="--"), "estimate")):
        ax.plot(*[p[:, i] for i in order], label=name, **style)
    ax.scatter(*[run.p_tru[:1, i] for i in order], color="tab:green", s=30, label="start")
    ax.scatter(*[run.p_tru[-1:, i] for i in order], color="tab:red", s=30, label="end")
    ax.set_xlabel(lab[0])
    ax.set_ylabel(lab[1])
    ax.set_zlabel(lab[2], labelpad=12)
    span = np.ptp(np.vstack([run.p_tru, run.p_est]), axis=0)[list(order)]
    horiz = max(span[0], span[1], 1e-3)
    # equal horizontal scale; height stretched to at least a quarter of it
    # zoom < 1 leaves room for the axis labels, which a 3D axes may draw outside its box
    ax.set_box_aspect((max(span[0], 1e-3), max(span[1], 1e-3), max(span[2], 0.25 * horiz)), zoom=0.85)
    if frame.name == "ned":
        ax.invert_zaxis()
    ax.legend(loc="upper left", fontsize="small")
    ax.set_title(f"Trajectory, {run.variant}, seed {run.seed} ({frame.world_desc})")
    w.save(fig, f"trajectory3d_{run.variant}")


def fig_error(run, frame, w):
    fig, ax = plt.subplots(figsize=(9, 4), constrained_layout=True)
    for a, b in run.hover:
        ax.axvspan(a, b, color="tab:orange", alpha=0.2, lw=0)
    ax.plot(run.t, run.err3d, color="tab:red", lw=1.0, label="3D position error")
    rms = float(np.sqrt(np.mean(run.err3d ** 2)))
    ax.axhline(rms, color="k", lw=0.8, ls=":", label=f"RMS {rms:.3g} m")
    handles, _ = ax.get_legend_handles_labels()
    if run.hover:
        handles.append(Patch(color="tab:orange", alpha=0.2, label="hover windows"))
    ax.legend(handles=handles, loc="upper right", fontsize="small")
    ax.set_xlim(run.t[0], run.t[-1])
    ax.set_ylim(bottom=0)
    ax.set_xlabel("time from the first state (s)")
    ax.set_ylabel("|p_est − p_true| (m)")
    ax.grid(True, alpha=0.3)
    ax.set_title(f"3D position error, {run.variant}, seed {run.seed}")
    w.save(fig, f"error_{run.variant}")


def fig_rms(values, w):
    """values: [(variant, [(seed, rms), ...])] in plot order, lists non-empty."""
    names = [v for v, _ in values]
    arrs = [np.array([r for _, r in vals]) for _, vals in values]
    means = np.array([a.mean() for a in arrs])
    stds = np.array([a.std(ddof=1) if len(a) > 1 else 0.0 for a in arrs])
    allv = np.concatenate(arrs)
    log = allv.min() > 0 and allv.max() / allv.min() > 100
    x = np.arange(len(names))
    fig, ax = plt.subplots(figsize=(max(5, 1.2 * len(names) + 2), 4.5), constrained_layout=True)
    lower = np.minimum(stds, means * 0.999) if log else stds  # keep bars above 0 on a log axis
    ax.bar(x, means, color="tab:blue", alpha=0.6, label="mean over seeds")
    ax.errorbar(x, means, yerr=[lower, stds], fmt="none", ecolor="k", capsize=4, label="± std (ddof=1)")
    for i, a in enumerate(arrs):
        jitter = np.linspace(-0.15, 0.15, len(a)) if len(a) > 1 else np.zeros(1)
        ax.scatter(x[i] + jitter, a, color="k", s=10, zorder=3,
                   label="individual seeds" if i == 0 else None)
    ax.set_xticks(x)
    ax.set_xticklabels([f"{n}\n(n={len(a)})" for n, a in zip(names, arrs)])
    if log:
        ax.set_yscale("log")
    ax.set_ylabel("3D position RMS (m)" + (", log scale" if log else ""))
    ax.set_xlabel("variant (n: seeds)")
    ax.grid(True, axis="y", alpha=0.3, which="both" if log else "major")
    ax.legend(loc="best", fontsize="small")
    ax.set_title("3D position RMS per variant")
    w.save(fig, "rms_per_variant")


def read_metrics(exp):
    """EXP/metrics.csv -> {variant: {column: [values of the ok runs]}}."""
    path = os.path.join(exp, "metrics.csv")
    rows = {}
    with open(path, newline="") as f:
        header = f.readline().strip().split(",")
        for line in f:
            cells = line.rstrip("\n").split(",")
            if len(cells) != len(header):
                continue
            row = dict(zip(header, cells))
            if row.get("status") != "ok":
                continue
            cols = rows.setdefault(row["variant"], {})
            for k, v in row.items():
                if k.endswith("_rms") and v != "":
                    cols.setdefault(k, []).append(float(v))
    return rows


MAX_LINES = 8


def fig_sweeps(exp, frame, w):
    """One figure per sweep and axis: every RMS column against the axis' values."""
    path = os.path.join(exp, "sweeps.json")
    if not os.path.isfile(path):
        return []
    with open(path) as f:
        sweeps = json.load(f)["sweeps"]
    metrics = read_metrics(exp)
    axes_names = ["N", "E", "D"] if frame.name == "ned" else ["x", "y", "z"]
    columns = [(f"{a}_rms", f"{a} RMS (m)") for a in axes_names + ["3D"]] + \
              [(f"{a}_rms", f"{a} RMS (rad)") for a in ("roll", "pitch", "yaw")]
    names = []
    for sw in sweeps:
        axes = sw["axes"]
        points = sw["points"]
        for ai, axis in enumerate(axes):
            others = [j for j in range(len(axes)) if j != ai]
            groups = {}
            for pt in points:
                key = tuple(pt["values"][j] for j in others)
                groups.setdefault(key, []).append(pt)
            if len(groups) > MAX_LINES:
                warn(f"sweep {sw['name']}: {len(groups)} combinations of the other keys; "
                     f"sweep_{sw['name']}_{axis['label']} shows the first {MAX_LINES}")
            numeric = axis["numeric"]
            order = axis["values"]
            fig, axs = plt.subplots(2, 4, figsize=(16, 7.5), constrained_layout=True)
            axs = axs.ravel()
            plotted = False
            for gi, (key, pts) in enumerate(list(groups.items())[:MAX_LINES]):
                label = ", ".join(f"{axes[j]['label']}={v}" for j, v in zip(others, key)) or None
                pts = sorted(pts, key=lambda p: order.index(p["values"][ai]))
                xs = [float(p["values"][ai]) if numeric else order.index(p["values"][ai]) for p in pts]
                for ci, (col, ylabel) in enumerate(columns):
                    ax = axs[ci]
                    mx, means, stds = [], [], []
                    for x, p in zip(xs, pts):
                        vals = metrics.get(p["variant"], {}).get(col, [])
                        if not vals:
                            continue
                        a = np.array(vals)
                        mx.append(x)
                        means.append(a.mean())
                        stds.append(a.std(ddof=1) if len(a) > 1 else 0.0)
                        ax.scatter([x] * len(a), a, color=f"C{gi}", s=6, alpha=0.35)
                    if mx:
                        plotted = True
                        ax.errorbar(mx, means, yerr=stds, color=f"C{gi}", marker="o", capsize=3,
                                    label=label if ci == 0 else None)
            for ci, (col, ylabel) in enumerate(columns):
                ax = axs[ci]
                if numeric and axis["log"]:
                    ax.set_xscale("log")
                if not numeric:
                    ax.set_xticks(range(len(order)))
                    ax.set_xticklabels(order, rotation=30, ha="right")
                ax.set_xlabel(axis["key"])
                ax.set_ylabel(ylabel)
                ax.grid(True, alpha=0.3, which="both")
            axs[-1].axis("off")
            if len(groups) > 1:
                axs[0].legend(fontsize="small", loc="best")
            fig.suptitle(f"sweep {sw['name']}: RMS error against {axis['key']} "
                         f"(mean over seeds, ± std; dots: seeds)")
            if plotted:
                name = f"sweep_{sw['name']}_{axis['label']}"
                w.save(fig, name)
                names.append(name)
            else:
                plt.close(fig)
                warn(f"sweep {sw['name']}: no successful runs; no figure for {axis['key']}")
    return names


def sweep_points(exp):
    path = os.path.join(exp, "sweeps.json")
    if not os.path.isfile(path):
        return set()
    with open(path) as f:
        return {p["variant"] for sw in json.load(f)["sweeps"] for p in sw["points"]}


# ---------------------------------------------------------------- main


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog=__doc__.split("\n\n", 1)[1])
    ap.add_argument("exp", metavar="EXP", help="experiment folder")
    ap.add_argument("--variants", help="comma-separated variants, in plot order (default: all)")
    ap.add_argument("--seed", type=int, help="seed of the per-run figures (default: the smallest)")
    ap.add_argument("--frame", choices=["ned", "enu"], default="ned",
                    help="world frame of the figures (default: ned)")
    args = ap.parse_args(argv)

    exp = args.exp
    if not os.path.isdir(exp):
        fail(f"{exp}: no such folder", 2)
    runs_dir = os.path.join(exp, "runs")
    if not os.path.isdir(runs_dir):
        fail(f"{exp} has no runs (no folder {runs_dir})")
    present = sorted(d for d in os.listdir(runs_dir)
                     if os.path.isdir(os.path.join(runs_dir, d)) and seed_dirs(os.path.join(runs_dir, d)))
    if not present:
        fail(f"{exp} has no runs (no {runs_dir}/<variant>/seed_<n> folders)")

    if args.variants:
        wanted = [v.strip() for v in args.variants.split(",") if v.strip()]
        unknown = [v for v in wanted if v not in present]
        if unknown:
            warn(f"no runs for variant(s) {', '.join(unknown)} in {runs_dir}; skipped")
        variants = [v for v in wanted if v in present]
        if not variants:
            fail(f"none of the variants {', '.join(wanted)} has runs in {runs_dir} "
                 f"(present: {', '.join(present)})")
    else:
        variants = variant_order(exp, present)
        swept = sweep_points(exp)
        if swept and any(v not in swept for v in variants):
            variants = [v for v in variants if v not in swept]  # the sweeps have figures of their own
        elif swept:
            variants = []

    frame = Frame(args.frame)
    if not variants:  # only sweeps: their figures are all there is
        w = Writer(os.path.join(exp, "figures"))
        sweep_figures = fig_sweeps(exp, frame, w)
        if not w.written:
            fail(f"no figures written for {exp}: the sweeps have no successful runs")
        print(f"kestrel_figures: {len(sweep_figures)} sweep figure(s); wrote {len(w.written)} file(s):")
        for p in w.written:
            print(p)
        return 0
    seeds = {v: seed_dirs(os.path.join(runs_dir, v)) for v in variants}

    # usable runs: states for the per-run figures, summary for the RMS bars
    def has_states(d):
        return os.path.isfile(os.path.join(d, f"states_{BODY}.csv"))

    usable = {v: {s: d for s, d in sd.items()
                  if has_states(d) or os.path.isfile(os.path.join(d, "summary.json"))}
              for v, sd in seeds.items()}
    for v, sd in seeds.items():
        for s in sorted(set(sd) - set(usable[v])):
            warn(f"{v}/seed_{s}: no states_{BODY}.csv nor summary.json (crashed run?); skipped")
    if not any(usable.values()):
        fail(f"{exp} has no usable runs (every run folder lacks states and summary)")

    if args.seed is not None:
        seed = args.seed
    else:
        with_states = [s for v in variants for s, d in usable[v].items() if has_states(d)]
        seed = min(with_states) if with_states else min(s for v in variants for s in usable[v])

    w = Writer(os.path.join(exp, "figures"))
    runs_plotted = 0
    for v in variants:
        d = usable[v].get(seed)
        if d is None:
            warn(f"{v}: no usable run for seed {seed}; no per-run figures")
            continue
        if not has_states(d):
            warn(f"{v}/seed_{seed}: no states_{BODY}.csv (crashed run?); no per-run figures")
            continue
        try:
            run = Run(v, seed, d, exp, frame)
        except (OSError, ValueError, KeyError, IndexError) as e:
            warn(f"{v}/seed_{seed}: {e}; no per-run figures")
            continue
        for f in (fig_position, fig_attitude, fig_trajectory3d, fig_error):
            f(run, frame, w)
        runs_plotted += 1

    rms_values = []
    for v in variants:
        vals = []
        for s, d in sorted(usable[v].items()):
            path = os.path.join(d, "summary.json")
            if not os.path.isfile(path):
                warn(f"{v}/seed_{s}: no summary.json (crashed run?); left out of rms_per_variant")
                continue
            try:
                vals.append((s, rms_3d(path)))
            except (OSError, ValueError, KeyError, TypeError) as e:
                warn(f"{path}: no bodies.{BODY}.metrics.position_m.3d.rms ({e}); left out")
        if vals:
            rms_values.append((v, vals))
        else:
            warn(f"{v}: no summary with a 3D position RMS; not in rms_per_variant")
    if rms_values:
        fig_rms(rms_values, w)
    sweep_figures = fig_sweeps(exp, frame, w)

    if not w.written:
        fail(f"no figures written for {exp} (seed {seed}, variants {', '.join(variants)})")
    print(f"kestrel_figures: seed {seed}, frame {frame.name}, {runs_plotted} run(s) plotted, "
          f"{len(rms_values)} variant(s) in rms_per_variant, {len(sweep_figures)} sweep figure(s); wrote {len(w.written)} file(s):")
    for p in w.written:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
