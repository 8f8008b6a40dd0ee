"""Errors arrive as kestrel exceptions with the messages `kestrel` prints:
YAML and value errors with file:line:column, a missing data file as a
DataError naming it, an unknown plugin as a PluginError."""

import os
import shutil
import subprocess
import tempfile
import unittest

import kestrel
from support import FIGURE8, KESTREL_BIN, figure8_data


class ErrorsTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory(prefix="kestrel_py_errors_")

    def tearDown(self):
        self.tmp.cleanup()

    def write(self, name, text):
        path = os.path.join(self.tmp.name, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    def cli_validate(self, path, *sets):
        if not KESTREL_BIN:
            self.skipTest("KESTREL_BIN not set (run through ctest)")
        args = [KESTREL_BIN, "validate", path]
        for s in sets:
            args += ["--set", s]
        return subprocess.run(args, capture_output=True, text=True)

    def test_hierarchy(self):
        for cls in (kestrel.ConfigError, kestrel.DataError, kestrel.PluginError, kestrel.HealthError,
                    kestrel.ExperimentError):
            self.assertTrue(issubclass(cls, kestrel.Error), cls)
        self.assertTrue(issubclass(kestrel.Error, Exception))

    def test_yaml_syntax_error_names_file_line_column(self):
        path = self.write("broken.yaml", "kestrel: 1\nname: broken\nbodies: {uav: [1, 2}\n")
        with self.assertRaises(kestrel.ConfigError) as c:
            kestrel.load_pipeline(path)
        e = c.exception
        self.assertRegex(str(e), "^" + path.replace(".", r"\.") + r":3:\d+: ")
        self.assertEqual(len(e.diagnostics), 1)
        d = e.diagnostics[0]
        self.assertEqual((d.file, d.line), (path, 3))
        self.assertGreater(d.column, 0)
        self.assertEqual(str(d), str(e))
        # The same message as the command's.
        cli = self.cli_validate(path)
        self.assertEqual(cli.returncode, 1)
        self.assertEqual(cli.stderr, str(e) + "\n1 configuration error\n")

    def test_value_errors_all_at_once_with_key_paths(self):
        path = self.write("bad_values.yaml", "extends: " + FIGURE8 + "\n"
                          "factors:\n  position:\n    sigma: -1\n"
                          "estimator:\n  type: kalman\n")
        with self.assertRaises(kestrel.ConfigError) as c:
            kestrel.load_pipeline(path, {"data.dir": figure8_data()})
        e = c.exception
        keys = {d.key_path: d for d in e.diagnostics}
        self.assertIn("factors.position.sigma", keys)
        self.assertIn("estimator.type", keys)
        self.assertEqual((keys["factors.position.sigma"].file, keys["factors.position.sigma"].line,
                          keys["factors.position.sigma"].column), (path, 4, 12))
        self.assertIn(f"{path}:4:12: factors.position.sigma: ", str(e))
        cli = self.cli_validate(path, "data.dir=" + figure8_data())
        self.assertEqual(cli.stderr, f"{e}\n{len(e.diagnostics)} configuration errors\n")

    def test_override_error_names_the_command_line(self):
        with self.assertRaises(kestrel.ConfigError) as c:
            kestrel.load_pipeline(FIGURE8, {"data.dir": figure8_data(), "factors.position.sigma": "soft"})
        self.assertIn("<command line: --set factors.position.sigma=soft>: factors.position.sigma: ", str(c.exception))
        self.assertIn("factors.position.sigma", str(c.exception))

    def test_missing_file_is_a_config_error(self):
        with self.assertRaises(kestrel.ConfigError) as c:
            kestrel.load_pipeline(os.path.join(self.tmp.name, "absent.yaml"))
        self.assertIn("absent.yaml", str(c.exception))

    def copy_data(self):
        data = os.path.join(self.tmp.name, "data")
        shutil.copytree(figure8_data(), data)
        return data

    def test_data_file_missing_at_load_is_a_config_error_at_its_key(self):
        data = self.copy_data()
        os.remove(os.path.join(data, "position.csv"))
        with self.assertRaises(kestrel.ConfigError) as c:
            kestrel.load_pipeline(FIGURE8, {"data.dir": data})
        self.assertRegex(str(c.exception), r"pipeline\.yaml:\d+:\d+: data\.topics\./uav/position\.file: file not found: "
                         + os.path.join(data, "position.csv"))
        cli = self.cli_validate(FIGURE8, "data.dir=" + data)
        self.assertEqual(cli.stderr, f"{c.exception}\n1 configuration error\n")

    def test_bad_data_line_is_a_data_error_naming_file_and_line(self):
        data = self.copy_data()
        path = os.path.join(data, "position.csv")
        with open(path) as f:
            lines = f.readlines()
        lines[5] = "not,a,number,row\n"
        with open(path, "w") as f:
            f.writelines(lines)
        with self.assertRaises(kestrel.DataError) as c:
            kestrel.load_pipeline(FIGURE8, {"data.dir": data}).run(os.path.join(self.tmp.name, "out"), quiet=True)
        self.assertIn(path + ":6: ", str(c.exception))
        if KESTREL_BIN:
            cli = subprocess.run([KESTREL_BIN, "run", FIGURE8, "--set", "data.dir=" + data, "-q", "-o",
                                  os.path.join(self.tmp.name, "cli_out")], capture_output=True, text=True)
            self.assertEqual(cli.returncode, 1)
            self.assertTrue(cli.stderr.endswith(f"error: {c.exception}\n"), cli.stderr)

    def test_undecodable_bytes_in_a_message_stay_a_data_error(self):
        data = self.copy_data()
        path = os.path.join(data, "position.csv")
        with open(path, "rb") as f:
            lines = f.readlines()
        lines[5] = b"\xff\xfe,1,2,3\n"
        with open(path, "wb") as f:
            f.writelines(lines)
        with self.assertRaises(kestrel.DataError) as c:
            kestrel.load_pipeline(FIGURE8, {"data.dir": data}).run(os.path.join(self.tmp.name, "out"), quiet=True)
        self.assertIn(path + ":6: ", str(c.exception))

    def test_unknown_plugin_is_a_config_error(self):
        with self.assertRaises(kestrel.ConfigError) as c:
            kestrel.load_pipeline(FIGURE8, {"data.dir": figure8_data(), "factors.position.plugin": "no_such_plugin"})
        self.assertIn("no factor plugin named 'no_such_plugin'", str(c.exception))

    def test_a_library_that_is_no_plugin_is_a_plugin_error(self):
        folder = os.path.join(self.tmp.name, "plugins")
        os.mkdir(folder)
        bogus = os.path.join(folder, "bogus.so")
        with open(bogus, "w") as f:
            f.write("not a shared library\n")
        saved = os.environ.get("KESTREL_PLUGIN_PATH")
        os.environ["KESTREL_PLUGIN_PATH"] = folder
        try:
            self.assertEqual(kestrel.plugin_search_path()[0], folder)
            with self.assertRaises(kestrel.PluginError) as c:
                kestrel.load_pipeline(FIGURE8, {"data.dir": figure8_data()})
        finally:
            if saved is None:
                del os.environ["KESTREL_PLUGIN_PATH"]
            else:
                os.environ["KESTREL_PLUGIN_PATH"] = saved
        self.assertIn(bogus + ": cannot be loaded as a shared library", str(c.exception))

    def test_bad_overrides_argument(self):
        with self.assertRaises(TypeError):
            kestrel.load_pipeline(FIGURE8, "data.dir=x")
        with self.assertRaises(TypeError):
            kestrel.load_pipeline(FIGURE8, ["no equals sign"])

    def test_strict_raises_health_error_with_the_result(self):
        # Position fixes said to be 1 mm: the fit is far worse than that (health warnings).
        p = kestrel.load_pipeline(FIGURE8, {"data.dir": figure8_data(), "factors.position.sigma": 0.001})
        with self.assertLogs("kestrel", level="WARNING") as logs:  # quiet: still the health findings
            r = p.run(os.path.join(self.tmp.name, "lax"), quiet=True)
        self.assertEqual(r.status, "warnings")
        self.assertGreater(len(r.findings), 0)
        self.assertEqual(len(logs.output), len(r.findings))
        self.assertIn("health: ", logs.output[0])
        with self.assertLogs("kestrel", level="WARNING"):
            with self.assertRaises(kestrel.HealthError) as c:
                p.run(os.path.join(self.tmp.name, "strict"), quiet=True, strict=True)
        self.assertIsInstance(c.exception.result, kestrel.Result)
        self.assertEqual(c.exception.result.status, "warnings")
        self.assertIn(f"strict: {len(r.findings)} health warnings", str(c.exception))


if __name__ == "__main__":
    unittest.main()
