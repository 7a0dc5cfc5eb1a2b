"""The studies over REST against the real server: sweep jobs over grids of several axes and
searches for the cheapest gait as jobs (api.md), each checked against the command line's own
results for the same gaits, and every refusal named."""
import json
import os
import subprocess
import sys
import time
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from bopbop_server import BOPBOP, ServerTestCase  # noqa: E402

GRID = [{"parameter": "step_period", "from": 0.6, "to": 0.7, "step": 0.1},
        {"parameter": "step_length", "from": 0.15, "to": 0.25, "step": 0.05},
        {"parameter": "zmp_schedule[1].x", "from": -0.01, "to": 0.01, "step": 0.02}]
GRID_FLAGS = ["--period", "0.6:0.7:0.1", "--length", "0.15:0.25:0.05", "--zmp-x", "1=-0.01:0.01:0.02"]


def cli(*args):
    return subprocess.run([BOPBOP, *args], capture_output=True, text=True, check=True).stdout


def untimed(value):
    """`value` without its "solve_time"s and "elapsed": the rest must agree to the last digit."""
    if isinstance(value, dict):
        return {k: untimed(v) for k, v in value.items() if k not in ("solve_time", "elapsed")}
    if isinstance(value, list):
        return [untimed(v) for v in value]
    return value


def without_solve_time(csv_text):
    rows = [line.split(",") for line in csv_text.splitlines()]
    at = rows[0].index("solve_time")
    return [row[:at] + row[at + 1:] for row in rows]


class Studies(ServerTestCase):
    def assertError(self, answer, status, code, field=None):
        got_status, body = answer
        self.assertEqual(got_status, status, body)
        self.assertEqual(body["error"]["code"], code, body)
        if field is not None:
            self.assertEqual(body["error"].get("field"), field, body)
        return body["error"]

    def wait(self, href, timeout=120):
        """GETs `href` until its job is no longer running; the answers seen on the way, the last last."""
        seen, end = [], time.monotonic() + timeout
        while time.monotonic() < end:
            status, job = self.server.json("GET", href)
            self.assertEqual(status, 200, job)
            seen.append(job)
            if job["state"] != "running":
                return seen
            time.sleep(0.02)
        self.fail("%s still running after %d s" % (href, timeout))

    # --- sweep jobs over grids -----------------------------------------------------------
    def test_a_grid_sweep_job_equals_the_cli(self):
        status, started = self.server.json("POST", "/api/sweeps", {"grid": GRID, "gait": {}})
        self.assertEqual(status, 202, started)
        self.assertEqual(started["total"], 12)
        job = self.wait(started["href"])[-1]
        self.assertEqual(job["state"], "done")
        self.assertEqual(job["parameters"], ["step_period", "step_length", "zmp_schedule[1].x"])
        self.assertNotIn("parameter", job)  # only a one-axis sweep has one
        expected = json.loads(cli("sweep", *GRID_FLAGS))
        self.assertEqual(untimed(job["axes"]), untimed(expected["axes"]))
        self.assertEqual(untimed(job["results"]), untimed(expected["results"]))
        self.assertEqual(job["results"][3]["coordinates"],
                         {"step_period": 0.6, "step_length": 0.2, "zmp_schedule[1].x": 0.01})
        status, headers, data = self.server.request("GET", started["href"], headers={"Accept": "text/csv"})
        self.assertEqual(status, 200)
        expected = cli("sweep", *GRID_FLAGS, "--format", "csv")
        self.assertEqual(without_solve_time(data.decode()), without_solve_time(expected))

    def test_the_one_axis_form_keeps_its_answers(self):
        status, started = self.server.json("POST", "/api/sweeps", {"parameter": "zmp_schedule[2].x", "from": 0.02,
                                                                   "to": 0.04, "step": 0.01})
        self.assertEqual(status, 202, started)
        job = self.wait(started["href"])[-1]
        self.assertEqual(job["parameter"], "zmp_schedule[2].x")
        self.assertEqual([r["gait"]["zmp_schedule"][2]["x"] for r in job["results"]], [0.02, 0.03, 0.04])

    def test_bad_grids_name_the_field(self):
        def post(body):
            return self.server.json("POST", "/api/sweeps", body)
        axis = dict(GRID[0])
        self.assertError(post({"grid": "step_period"}), 400, "invalid_parameter", "grid")
        self.assertError(post({"grid": []}), 400, "invalid_parameter", "grid")
        self.assertError(post({"grid": [axis], "parameter": "step_period"}), 400, "invalid_parameter", "parameter")
        self.assertError(post({"grid": [dict(axis, x=1)]}), 400, "invalid_parameter", "x")
        self.assertError(post({"grid": [axis, {"parameter": "step_length", "from": 0.01, "to": 0.2, "step": 0.05}]}),
                         400, "invalid_parameter", "grid[1].from")
        self.assertError(post({"grid": [axis, {"parameter": "step_length", "from": 0.1}]}),
                         400, "invalid_parameter", "to")
        self.assertError(post({"grid": [{"parameter": "cadence", "from": 1, "to": 2, "step": 1}]}),
                         400, "invalid_parameter", "grid[0].parameter")
        self.assertError(post({"grid": [{"parameter": "zmp_schedule[3].x", "from": 0, "to": 0.01, "step": 0.01}]}),
                         400, "invalid_parameter", "grid[0].parameter")
        self.assertError(post({"grid": [{"parameter": "zmp_schedule[1].y", "from": 0, "to": 0.05, "step": 0.01}]}),
                         400, "invalid_parameter", "grid[0].to")  # off the sole
        self.assertError(post({"grid": [axis, axis]}), 400, "invalid_parameter", "grid")
        big = [{"parameter": "step_period", "from": 0.5, "to": 1.2, "step": 0.05},
               {"parameter": "step_length", "from": 0.05, "to": 0.34, "step": 0.02}]  # 15 x 15 > 200 points
        error = self.assertError(post({"grid": big}), 400, "invalid_parameter", "grid")
        self.assertIn("200", error["message"])

    # --- searches for the cheapest gait --------------------------------------------------
    def test_a_search_reports_its_progress_then_the_cli_result(self):
        vary = ["zmp_schedule[0].x", "zmp_schedule[1].x", "zmp_schedule[2].x"]
        status, started = self.server.json("POST", "/api/optimizations", {"vary": vary, "max_evaluations": 60})
        self.assertEqual(status, 202, started)
        seen = self.wait(started["href"])
        job = seen[-1]
        self.assertEqual(job["state"], "done", job)
        evaluations = [s["evaluations"] for s in seen]
        self.assertEqual(evaluations, sorted(evaluations))  # progress only goes forward
        self.assertEqual(job["evaluations"], job["result"]["evaluations"])
        self.assertEqual(job["best"], job["result"]["optimum"]["value"])
        expected = json.loads(cli("optimize", "--vary", ",".join(vary), "--max-evaluations", "60"))
        self.assertEqual(untimed(job["result"]), untimed(expected))
        status, listing = self.server.json("GET", "/api/optimizations")
        self.assertIn(started["id"], [o["id"] for o in listing["optimizations"]])

    def test_a_search_at_a_fixed_speed_with_bounds(self):
        body = {"vary": [{"parameter": "step_period", "min": 0.6, "max": 0.9}], "speed": 0.3, "criterion": "peak_power",
                "gait": {"step_length": 0.25}}
        status, started = self.server.json("POST", "/api/optimizations", body)
        self.assertEqual(status, 202, started)
        result = self.wait(started["href"])[-1]["result"]
        self.assertEqual(result["vary"], [{"parameter": "step_period", "min": 0.6, "max": 0.9}])
        gait = result["optimum"]["gait"]
        self.assertAlmostEqual(gait["step_length"], 0.3 * gait["step_period"], places=15)
        self.assertEqual(result["start"]["gait"]["step_period"], 0.75)  # the live gait's, with L = speed T
        self.assertAlmostEqual(result["start"]["gait"]["step_length"], 0.225, places=15)

    def test_a_search_is_cancelled_or_fails(self):
        long = {"vary": ["zmp_schedule[0].x", "zmp_schedule[0].y", "zmp_schedule[1].x", "zmp_schedule[1].y",
                         "zmp_schedule[2].x", "zmp_schedule[2].y"], "tolerance": 1e-5, "max_evaluations": 2000}
        ids = []
        for _ in range(2):
            status, started = self.server.json("POST", "/api/optimizations", long)
            self.assertEqual(status, 202, started)
            ids.append(started["id"])
        self.assertError(self.server.json("POST", "/api/optimizations", long), 429, "too_many_optimizations")
        for job_id in ids:
            self.assertEqual(self.server.json("DELETE", "/api/optimizations/" + job_id)[0], 202)
        for job_id in ids:
            job = self.wait("/api/optimizations/" + job_id)[-1]
            self.assertEqual(job["state"], "cancelled")
            self.assertEqual(job["result"]["stop"], "cancelled")
            self.assertLess(job["result"]["evaluations"], 2000)
        infeasible = {"vary": ["zmp_schedule[0].y"],
                      "gait": {"step_period": 0.5, "step_length": 0.34,
                               "zmp_schedule": [{"until": 1, "x": 0.076, "y": -0.0275}]}}
        status, started = self.server.json("POST", "/api/optimizations", infeasible)
        self.assertEqual(status, 202, started)
        job = self.wait(started["href"])[-1]
        self.assertEqual(job["state"], "failed")
        self.assertEqual(job["error"]["code"], "infeasible")
        self.assertNotIn("result", job)

    def test_bad_searches_name_the_field(self):
        def post(body):
            return self.server.json("POST", "/api/optimizations", body)
        self.assertError(post({}), 400, "invalid_parameter", "vary")
        self.assertError(post({"vary": []}), 400, "invalid_parameter", "vary")
        self.assertError(post({"vary": [3]}), 400, "invalid_parameter", "vary[0]")
        self.assertError(post({"vary": ["cadence"]}), 400, "invalid_parameter", "vary[0].parameter")
        self.assertError(post({"vary": [{"parameter": "step_period", "min": 0.3}]}), 400, "invalid_parameter",
                         "step_period")
        self.assertError(post({"vary": [{"parameter": "step_period", "low": 0.6}]}), 400, "invalid_parameter", "low")
        self.assertError(post({"vary": ["step_length"], "speed": 0.3}), 400, "invalid_parameter", "step_length")
        self.assertError(post({"vary": ["step_period"], "speed": 2}), 400, "invalid_parameter", "speed")
        self.assertError(post({"vary": ["step_period"], "criterion": "cost"}), 400, "invalid_parameter", "criterion")
        self.assertError(post({"vary": ["step_period"], "max_evaluations": 2001}), 400, "invalid_parameter",
                         "max_evaluations")
        self.assertError(post({"vary": ["step_period"], "max_evaluations": 2.5}), 400, "invalid_parameter",
                         "max_evaluations")
        self.assertError(post({"vary": ["step_period"], "tolerance": 0.5}), 400, "invalid_parameter", "tolerance")
        self.assertError(post({"vary": ["step_period"], "gait": {"step_period": 2}}), 400, "invalid_parameter",
                         "step_period")
        self.assertError(post({"vary": ["step_period"], "rate": 100}), 400, "invalid_parameter", "rate")
        self.assertError(self.server.json("GET", "/api/optimizations/999"), 404, "not_found")
        self.assertError(self.server.json("DELETE", "/api/optimizations/999"), 404, "not_found")

    def test_openapi_describes_the_study_routes(self):
        _, doc = self.server.json("GET", "/api/openapi.json")
        for path, methods in {"/api/optimizations": ["get", "post"], "/api/optimizations/{id}": ["get", "delete"],
                              "/api/sweeps": ["get", "post"]}.items():
            for method in methods:
                self.assertIn(method, doc["paths"][path], path)
        schemas = doc["components"]["schemas"]
        self.assertEqual(schemas["OptimizationRequest"]["properties"]["criterion"]["enum"],
                         ["energy_per_metre", "mean_power", "peak_power", "positive_work_per_metre"])
        self.assertEqual(schemas["OptimizationRequest"]["properties"]["max_evaluations"]["maximum"], 2000)
        self.assertIn("grid", schemas["SweepRequest"]["properties"])


if __name__ == "__main__":
    unittest.main(verbosity=2)
