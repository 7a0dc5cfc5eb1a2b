"""examples/ against the real server: the Python sweep script and the curl lines."""
import os
import shutil
import subprocess
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from bopbop_server import SOURCE, Server  # noqa: E402


class Examples(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = Server().start()
        cls.url = "http://127.0.0.1:%d" % cls.server.port

    @classmethod
    def tearDownClass(cls):
        cls.server.stop()

    def test_sweep_script_sets_a_gait_sweeps_and_prints_a_table(self):
        result = subprocess.run(["/usr/bin/python3", os.path.join(SOURCE, "examples", "sweep.py"), "--url", self.url,
                                 "--period", "0.7", "--from", "0.15", "--to", "0.25", "--step", "0.05"],
                                capture_output=True, text=True, timeout=120)
        self.assertEqual(result.returncode, 0, result.stderr)
        rows = result.stdout.strip().splitlines()
        self.assertIn("step_length m", rows[0])
        self.assertEqual([row.split()[0] for row in rows[1:]], ["0.150", "0.200", "0.250"])
        self.assertTrue(all(row.split()[1] == "yes" for row in rows[1:]), result.stdout)
        _, gait = self.server.json("GET", "/api/gait")
        period = (gait["pending"] or gait)["gait"]["step_period"]
        self.assertEqual(period, 0.7)

    def test_sweep_script_reports_a_refusal(self):
        result = subprocess.run(["/usr/bin/python3", os.path.join(SOURCE, "examples", "sweep.py"), "--url", self.url,
                                 "--period", "5"], capture_output=True, text=True, timeout=60)
        self.assertEqual(result.returncode, 1)
        self.assertIn("400 invalid_parameter", result.stderr)

    @unittest.skipUnless(shutil.which("curl"), "curl is not installed")
    def test_curl_lines_for_every_endpoint(self):
        # A guard against a hang, not a speed limit: on a loaded 2-core machine the script's solves,
        # sweeps, search and figures take two minutes.
        result = subprocess.run(["bash", os.path.join(SOURCE, "examples", "curl.sh"), self.url],
                                capture_output=True, text=True, timeout=240)
        self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
        for expected in (" -> 400", " -> 415", " -> 422", " -> 405", "step_period,step_length,converged",
                         "step_period,step_length,zmp_schedule[1].x,converged", "cheapest period: 0.7",
                         "figures: 4 figures", "again with its ETag -> 304"):
            self.assertIn(expected, result.stdout)


if __name__ == "__main__":
    unittest.main(verbosity=2)
