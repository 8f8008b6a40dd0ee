"""What a run produced: per body its trajectories as numpy arrays, the summary
(summary.json as a dict), the metrics against truth."""

import json

import numpy as np

from .tables import require_pandas

#: Column order of Trajectory.as_array(), the states_<body>.csv columns.
STATE_COLUMNS = ("t", "px", "py", "pz", "qx", "qy", "qz", "qw", "vx", "vy", "vz",
                 "bax", "bay", "baz", "bgx", "bgy", "bgz")
#: Tangent order of Trajectory.sigma (the sig_* columns): attitude (right
#: perturbation, rad), position, velocity, accelerometer bias, gyroscope bias.
SIGMA_COLUMNS = ("rx", "ry", "rz", "px", "py", "pz", "vx", "vy", "vz",
                 "bax", "bay", "baz", "bgx", "bgy", "bgz")


class Trajectory:
    """The states of one body, in time order, as estimated (full double
    precision; the run's files hold 9 significant digits).

    t_ns          (N,) int64, nanoseconds (the engine's time)
    t             (N,) float64, seconds
    position      (N,3) float64, m, world frame
    quaternion    (N,4) float64, x y z w, Hamilton, R_WB (the TUM file's order)
    velocity      (N,3) float64, m/s, world frame
    accel_bias    (N,3) float64, m/s^2, body frame
    gyro_bias     (N,3) float64, rad/s, body frame
    sigma         (N,15) float64 1-sigma in SIGMA_COLUMNS order, or None when
                  the run computed no covariance (estimator.covariance: true)
    pose_covariance  (N,6,6) [attitude, position] (N,3,3 for a position-only
                  body) of the real-time states with estimator.covariance
                  under fixed_lag, or None
    """

    def __init__(self, body, kind, arrays):
        self.body = body
        self.kind = kind  #: "smoothed" or "realtime"
        self.t_ns = arrays["t_ns"]
        self.t = arrays["t"]
        self.position = arrays["position"]
        self.quaternion = arrays["quaternion"]
        self.velocity = arrays["velocity"]
        self.accel_bias = arrays["accel_bias"]
        self.gyro_bias = arrays["gyro_bias"]
        self.sigma = arrays["sigma"]
        self.pose_covariance = arrays["pose_covariance"]

    def __len__(self):
        return len(self.t_ns)

    def as_array(self):
        """(N,17) float64 in STATE_COLUMNS order (the states_<body>.csv columns)."""
        return np.column_stack([self.t, self.position, self.quaternion, self.velocity,
                                self.accel_bias, self.gyro_bias])

    def to_pandas(self):
        """A pandas.DataFrame with STATE_COLUMNS (and sig_* when there is a sigma)."""
        pandas = require_pandas("Trajectory.to_pandas")
        frame = pandas.DataFrame(self.as_array(), columns=STATE_COLUMNS)
        frame.insert(0, "t_ns", self.t_ns)
        if self.sigma is not None:
            for i, c in enumerate(SIGMA_COLUMNS):
                frame["sig_" + c] = self.sigma[:, i]
        return frame

    def __repr__(self):
        span = f", {self.t[0]:.3f}..{self.t[-1]:.3f} s" if len(self) else ""
        return f"<kestrel.Trajectory {self.body} ({self.kind}): {len(self)} states{span}>"


class BodyResult:
    """One body's results: ``trajectory`` (the smoothed, final estimate),
    ``realtime`` (fixed_lag: each state as estimated when it was the newest;
    else None), ``summary`` (its summary.json section), ``metrics`` and
    ``realtime_metrics`` (against its truth; None without truth)."""

    def __init__(self, name, raw, summary):
        self.name = name
        self.trajectory = Trajectory(name, "smoothed", raw["final"])
        self.realtime = Trajectory(name, "realtime", raw["realtime"]) if raw["realtime"] is not None else None
        self.summary = summary
        self.metrics = summary.get("metrics")
        self.realtime_metrics = summary.get("realtime_metrics")

    def __repr__(self):
        return f"<kestrel.BodyResult {self.name}: {len(self.trajectory)} states>"


class Result:
    """The outcome of one run (Pipeline.run, kestrel.run).

    output_dir  the folder the outputs went to (absolute)
    files       every file written
    summary     summary.json as a dict (also when outputs.summary is false)
    status      health: "ok", "warnings" or "diverged"
    findings    the health findings (summary["health"]["findings"])
    bodies      {name: BodyResult}; result["uav"] is result.bodies["uav"]
    metrics     {body: metrics dict} for the bodies with truth
    """

    def __init__(self, raw):
        self.output_dir = raw["output_dir"]
        self.files = list(raw["files"])
        self.summary = json.loads(raw["summary_json"])
        self.status = raw["status"]
        self.findings = self.summary.get("health", {}).get("findings", [])
        sections = self.summary.get("bodies", {})
        self.bodies = {name: BodyResult(name, t, sections.get(name, {}))
                       for name, t in raw["trajectories"].items()}
        self.metrics = {name: b.metrics for name, b in self.bodies.items() if b.metrics is not None}

    def __getitem__(self, body):
        return self.bodies[body]

    def trajectory(self, body=None):
        """The smoothed trajectory of `body` (of the only body when None)."""
        if body is None:
            if len(self.bodies) != 1:
                raise ValueError(f"the run has {len(self.bodies)} bodies ({', '.join(self.bodies)}): name one")
            body = next(iter(self.bodies))
        return self.bodies[body].trajectory

    def __repr__(self):
        return f"<kestrel.Result {self.summary.get('pipeline')}: {self.status}, bodies {list(self.bodies)}, in {self.output_dir}>"
