"""kestrel.run_experiment on a short simulated scenario (the e2e experiment
test's: the study pipeline, 30 s, two variants, two seeds): the tables as
records equal to the CSV files, the paired tables, failures, resume, pandas."""

import csv
import math
import os
import tempfile
import unittest

import kestrel
from support import SOURCE_DIR, UAV_UGV_SIM, without_pandas


def experiment(extra=""):
    return ("kestrel_experiment: 1\n"
            "name: small\n"
            f"pipeline: {SOURCE_DIR}/configs/study/uav_ugv.yaml\n"
            f"scenario: {{program: {UAV_UGV_SIM}, args: [--set, duration=30, --set, output.bag=false, "
            "--set, output.csv=true]}\n"
            "seeds: [1, 2]\n"
            "compare: {baseline: lidar}\n"
            "variants:\n"
            "  lidar: {set: {factors.uwb.enabled: false, factors.badger.enabled: false}}\n"
            "  uwb_alt_hover: {set: {factors.altimeter.enabled: true, factors.hover.enabled: true}}\n" + extra)


def csv_records(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def same(text, value):
    if text == "":
        return value is None
    if isinstance(value, str):
        return text == value
    if math.isnan(value):
        return text.lower() == "nan"
    return float(text) == value


class ExperimentTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        if not UAV_UGV_SIM:
            raise unittest.SkipTest("KESTREL_UAV_UGV_SIM_BIN not set (run through ctest)")
        cls.tmp = tempfile.TemporaryDirectory(prefix="kestrel_py_experiment_")
        cls.file = os.path.join(cls.tmp.name, "small.yaml")
        with open(cls.file, "w") as f:
            f.write(experiment())
        cls.out = os.path.join(cls.tmp.name, "out")
        cls.result = kestrel.run_experiment(cls.file, output_dir=cls.out, jobs=2, quiet=True)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_result(self):
        r = self.result
        self.assertTrue(r.ok, r.failures)
        self.assertEqual(r.output_dir, os.path.abspath(self.out))
        self.assertEqual(r.variants, ["lidar", "uwb_alt_hover"])
        self.assertEqual(r.seeds, [1, 2])
        self.assertEqual(sorted(r.tables), ["max", "paired_max", "paired_rms", "rms"])
        with open(os.path.join(self.out, "tables", "rms.md")) as f:
            self.assertEqual(r.rms_markdown, f.read())

    def test_tables_equal_the_csv_files(self):
        for name, path in (("rms", "tables/rms.csv"), ("max", "tables/max.csv"),
                           ("paired_rms", "tables/paired_rms.csv"), ("paired_max", "tables/paired_max.csv"),
                           ("metrics", "metrics.csv")):
            table = self.result.table(name)
            self.assertEqual(table.path, os.path.join(self.result.output_dir, path))
            on_disk = csv_records(table.path)
            with open(table.path) as f:
                self.assertEqual(table.csv, f.read(), name)
            self.assertEqual(len(table.records), len(on_disk), name)
            self.assertEqual(table.columns, list(on_disk[0].keys()), name)
            for got, want in zip(table.records, on_disk):
                self.assertEqual(list(got), list(want), name)
                for k in want:
                    self.assertTrue(same(want[k], got[k]), (name, k, want[k], got[k]))

    def test_table_contents(self):
        rms = self.result.tables["rms"].records
        self.assertEqual([r["variant"] for r in rms], ["lidar", "uwb_alt_hover"])
        self.assertEqual([r["n"] for r in rms], [2, 2])
        for r in rms:
            self.assertIsInstance(r["3D_mean"], float)
            self.assertGreater(r["3D_mean"], 0)
        paired = self.result.tables["paired_rms"].records
        self.assertEqual([(r["variant"], r["baseline"]) for r in paired], [("uwb_alt_hover", "lidar")])
        metrics = self.result.metrics.records
        self.assertEqual([(m["variant"], m["seed"], m["status"]) for m in metrics],
                         [("lidar", 1, "ok"), ("lidar", 2, "ok"), ("uwb_alt_hover", 1, "ok"), ("uwb_alt_hover", 2, "ok")])
        with self.assertRaises(KeyError):
            self.result.table("no_such_table")

    def test_to_pandas_without_pandas_says_what_to_use(self):
        with without_pandas():
            with self.assertRaises(ImportError) as c:
                self.result.to_pandas("rms")
        self.assertIn("needs pandas", str(c.exception))
        self.assertIn(".records", str(c.exception))

    def test_failed_runs_are_reported_and_check_raises(self):
        broken = os.path.join(self.tmp.name, "broken.yaml")
        with open(broken, "w") as f:
            f.write(experiment("  broken: {set: {factors.hover.enabled: true, factors.hover.sigma: -1}}\n"))
        out = os.path.join(self.tmp.name, "broken_out")
        r = kestrel.run_experiment(broken, output_dir=out, jobs=2, quiet=True, seeds=1)
        self.assertFalse(r.ok)
        self.assertEqual(len(r.failures), 1, r.failures)
        self.assertIn("broken/seed_1", r.failures[0])
        self.assertEqual([m["status"] for m in r.metrics.records], ["ok", "ok", "failed"])
        # Again with check: the finished runs are kept, the failed one fails again.
        with self.assertRaises(kestrel.ExperimentError) as c:
            kestrel.run_experiment(broken, output_dir=out, jobs=2, quiet=True, seeds=1, check=True)
        self.assertIn("broken/seed_1", str(c.exception))
        self.assertEqual(c.exception.result.failures, r.failures)

    def test_configuration_errors_raise(self):
        bad = os.path.join(self.tmp.name, "bad.yaml")
        with open(bad, "w") as f:
            f.write("kestrel_experiment: 1\nname: bad\n")
        with self.assertRaises(kestrel.ConfigError) as c:
            kestrel.run_experiment(bad, output_dir=os.path.join(self.tmp.name, "bad_out"), quiet=True)
        self.assertIn(bad, str(c.exception))
        with self.assertRaises(ValueError):
            kestrel.run_experiment(bad, seeds=0)


class ExperimentBesideOtherThreadsTest(unittest.TestCase):
    """An experiment waits for its own runs only: another thread's subprocesses keep their
    exit statuses while it runs (it used to reap them with waitpid(-1), and they reported 0)."""

    def test_other_threads_subprocesses_keep_their_exit_status(self):
        if not UAV_UGV_SIM:
            self.skipTest("KESTREL_UAV_UGV_SIM_BIN not set (run through ctest)")
        import subprocess
        import threading
        with tempfile.TemporaryDirectory(prefix="kestrel_py_threads_") as tmp:
            file = os.path.join(tmp, "small.yaml")
            with open(file, "w") as f:
                f.write(experiment().replace("seeds: [1, 2]", "seeds: [1]"))
            codes = []
            done = threading.Event()

            def other():
                while not done.is_set():
                    codes.append(subprocess.run(["sh", "-c", "sleep 0.02; exit 7"]).returncode)

            t = threading.Thread(target=other)
            t.start()
            try:
                result = kestrel.run_experiment(file, output_dir=os.path.join(tmp, "out"), jobs=2, quiet=True)
            finally:
                done.set()
                t.join()
            self.assertTrue(result.ok)
            self.assertGreater(len(codes), 10)
            self.assertEqual(set(codes), {7})


if __name__ == "__main__":
    unittest.main()
