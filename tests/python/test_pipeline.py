"""kestrel.load_pipeline / Pipeline.run / kestrel.run on the figure-of-eight
example: validation, numpy arrays equal to the files the run wrote, the
summary equal to summary.json, overrides, the fixed-lag real-time
trajectory and its covariances, the GIL released during a run, plugins found."""

import json
import os
import tempfile
import threading
import time
import unittest

import numpy as np

import kestrel
from support import FIGURE8, SOURCE_DIR, figure8_data, format_seconds, read_rows, same_number, without_pandas


def overrides(**extra):
    o = {"data.dir": figure8_data()}
    o.update(extra)
    return o


class PipelineTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="kestrel_py_pipeline_")
        cls.out = os.path.join(cls.tmp.name, "batch")
        cls.result = kestrel.load_pipeline(FIGURE8, overrides()).run(cls.out, quiet=True)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_load_and_validate(self):
        p = kestrel.load_pipeline(FIGURE8, overrides())
        self.assertEqual(p.name, "figure8")
        self.assertEqual(p.bodies, ["uav"])
        self.assertEqual(p.estimator, "batch")
        self.assertEqual(p.factors["position"]["plugin"], "position_prior")
        self.assertEqual(p.factors["position"]["bodies"], ["uav"])
        self.assertTrue(p.factors["position"]["enabled"])
        self.assertIn(figure8_data(), p.resolved_yaml)
        self.assertIs(p.validate(), p)
        self.assertIn("figure8", repr(p))

    def test_arrays_have_shapes_and_dtypes(self):
        r = self.result
        self.assertEqual(list(r.bodies), ["uav"])
        t = r["uav"].trajectory
        n = len(t)
        self.assertGreater(n, 500)  # 60 s at 10 Hz
        self.assertEqual(t.t_ns.dtype, np.int64)
        self.assertEqual(t.t.dtype, np.float64)
        self.assertEqual(t.t.shape, (n,))
        for name, k in (("position", 3), ("velocity", 3), ("quaternion", 4), ("accel_bias", 3), ("gyro_bias", 3)):
            a = getattr(t, name)
            self.assertEqual(a.dtype, np.float64, name)
            self.assertEqual(a.shape, (n, k), name)
        self.assertEqual(t.sigma.shape, (n, 15))  # estimator.covariance: true
        self.assertIsNone(t.pose_covariance)      # batch: no real-time covariances
        self.assertIsNone(r["uav"].realtime)
        self.assertTrue(np.all(np.diff(t.t_ns) > 0))
        np.testing.assert_array_equal(t.t, t.t_ns * 1e-9)
        np.testing.assert_allclose(np.linalg.norm(t.quaternion, axis=1), 1.0, atol=1e-9)
        self.assertEqual(t.as_array().shape, (n, 17))
        self.assertIs(r.trajectory(), t)

    def test_arrays_equal_the_tum_file(self):
        t = self.result["uav"].trajectory
        rows = read_rows(os.path.join(self.out, "trajectory_uav.tum"))
        self.assertEqual(len(rows), len(t))
        for i, row in enumerate(rows):
            self.assertEqual(row[0], format_seconds(t.t_ns[i]), i)
            values = list(t.position[i]) + list(t.quaternion[i])
            for j, text in enumerate(row[1:]):
                self.assertTrue(same_number(text, values[j]), (i, j, text, values[j]))

    def test_arrays_equal_the_states_csv(self):
        t = self.result["uav"].trajectory
        rows = read_rows(os.path.join(self.out, "states_uav.csv"), delimiter=",")
        header, rows = rows[0], rows[1:]
        self.assertEqual(tuple(header[:17]), kestrel.STATE_COLUMNS)
        self.assertEqual(header[17:], ["sig_" + c for c in kestrel.SIGMA_COLUMNS])
        self.assertEqual(len(rows), len(t))
        a = t.as_array()
        for i, row in enumerate(rows):
            self.assertEqual(row[0], format_seconds(t.t_ns[i]))
            for j in range(1, 17):
                self.assertTrue(same_number(row[j], a[i, j]), (i, header[j], row[j], a[i, j]))
            for j in range(15):
                self.assertTrue(same_number(row[17 + j], t.sigma[i, j]), (i, header[17 + j]))

    def test_summary_equals_summary_json(self):
        with open(os.path.join(self.out, "summary.json")) as f:
            on_disk = json.load(f)
        self.assertEqual(self.result.summary, on_disk)
        self.assertEqual(set(self.result.summary), set(on_disk))
        for key in ("pipeline", "bodies", "factors", "solver", "estimator", "health", "measurements"):
            self.assertIn(key, self.result.summary)
        self.assertIsInstance(self.result.summary["measurements"], int)
        self.assertIsInstance(self.result.summary["wall_time_s"], float)

    def test_result_fields(self):
        r = self.result
        self.assertEqual(r.output_dir, os.path.abspath(self.out))
        self.assertEqual(r.status, "ok")
        self.assertEqual(r.findings, r.summary["health"]["findings"])
        for name in ("pipeline.resolved.yaml", "trajectory_uav.tum", "states_uav.csv", "summary.json"):
            self.assertIn(os.path.join(r.output_dir, name), r.files)
            self.assertTrue(os.path.exists(os.path.join(r.output_dir, name)), name)
        m = r.metrics["uav"]
        self.assertIs(m, r["uav"].metrics)
        self.assertEqual(m, r.summary["bodies"]["uav"]["metrics"])
        self.assertLess(m["position_m"]["3d"]["rms"], 0.2)
        self.assertEqual(r.summary["bodies"]["uav"]["states"], len(r["uav"].trajectory))

    def test_override_changes_the_result(self):
        out = os.path.join(self.tmp.name, "sigma")
        r = kestrel.load_pipeline(FIGURE8, overrides(**{"factors.position.sigma": 1.0})).run(out, quiet=True)
        a, b = self.result["uav"].trajectory, r["uav"].trajectory
        self.assertEqual(len(a), len(b))
        self.assertGreater(np.abs(a.position - b.position).max(), 1e-4)
        self.assertGreater(np.abs(a.sigma[:, 3] - b.sigma[:, 3]).max(), 1e-3)
        # The list form is the same override.
        p = kestrel.load_pipeline(FIGURE8, ["data.dir=" + figure8_data(), "factors.position.sigma=1.0"])
        self.assertIn("sigma: 1", p.resolved_yaml)

    def test_fixed_lag_has_realtime_states_and_covariances(self):
        out = os.path.join(self.tmp.name, "fixed_lag")
        r = kestrel.run(FIGURE8, overrides(**{"estimator.type": "fixed_lag"}), output_dir=out, quiet=True)
        rt = r["uav"].realtime
        self.assertIsNotNone(rt)
        n = len(rt)
        self.assertGreater(n, 500)
        self.assertEqual(rt.pose_covariance.shape, (n, 6, 6))
        self.assertEqual(rt.sigma.shape, (n, 15))
        # sigma is the square root of the covariance's diagonal (attitude, position).
        diag = np.sqrt(np.einsum("nii->ni", rt.pose_covariance))
        np.testing.assert_allclose(rt.sigma[:, :6], diag, rtol=1e-12)
        np.testing.assert_allclose(rt.pose_covariance, np.transpose(rt.pose_covariance, (0, 2, 1)), atol=1e-12)
        rows = read_rows(os.path.join(out, "trajectory_uav.realtime.tum"))
        self.assertEqual(len(rows), n)
        for i in (0, n // 2, n - 1):
            self.assertEqual(rows[i][0], format_seconds(rt.t_ns[i]))
            for j in range(3):
                self.assertTrue(same_number(rows[i][1 + j], rt.position[i, j]))
        self.assertIn("realtime_metrics", r.summary["bodies"]["uav"])
        self.assertEqual(r["uav"].realtime_metrics, r.summary["bodies"]["uav"]["realtime_metrics"])

    def test_gil_is_released_during_a_run(self):
        p = kestrel.load_pipeline(FIGURE8, overrides())
        done = threading.Event()
        box = {}

        def work():
            box["result"] = p.run(os.path.join(self.tmp.name, "thread"), quiet=True)
            done.set()

        thread = threading.Thread(target=work)
        start = time.monotonic()
        thread.start()
        ticks = 0
        while not done.is_set():
            ticks += 1
            time.sleep(0.001)
        thread.join()
        wall = time.monotonic() - start
        self.assertIn("result", box)
        # With the GIL held by the run, this loop would stand still until the run ends
        # (a tick or two); released, it ticks every millisecond or so.
        self.assertGreater(ticks, 20, (ticks, wall))

    def test_runs_in_parallel_threads_equal_the_run_alone(self):
        p = kestrel.load_pipeline(FIGURE8, overrides())
        results = {}

        def work(i):
            results[i] = p.run(os.path.join(self.tmp.name, f"parallel_{i}"), quiet=True)

        threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        for i in range(2):
            a, b = results[i]["uav"].trajectory, self.result["uav"].trajectory
            np.testing.assert_array_equal(a.t_ns, b.t_ns)
            np.testing.assert_array_equal(a.as_array(), b.as_array())
            # The covariance differs from run to run in the last bits (sequential runs too).
            np.testing.assert_allclose(a.sigma, b.sigma, rtol=1e-9)

    def test_run_messages_go_to_the_kestrel_logger(self):
        with self.assertLogs("kestrel", level="INFO") as logs:
            kestrel.load_pipeline(FIGURE8, overrides()).run(os.path.join(self.tmp.name, "logged"))
        text = "\n".join(logs.output)
        self.assertIn("running pipeline 'figure8'", text)
        self.assertIn("measurements", text)

    def test_bundled_plugins_are_found_beside_the_engine_library(self):
        path = kestrel.plugin_search_path()
        lib = kestrel.engine_library()
        self.assertEqual(path[-1], os.path.join(os.path.dirname(lib), "kestrel", "plugins"))
        p = kestrel.load_pipeline(FIGURE8, overrides())
        files = dict(p.plugins)
        self.assertTrue(files["position_prior"].startswith(path[-1]), files)
        self.assertTrue(os.access(kestrel.kestrel_command(), os.X_OK))

    def test_to_pandas_without_pandas_says_what_to_use(self):
        with without_pandas():
            with self.assertRaises(ImportError) as c:
                self.result["uav"].trajectory.to_pandas()
        self.assertIn("needs pandas", str(c.exception))
        self.assertIn(".records", str(c.exception))


if __name__ == "__main__":
    unittest.main()
