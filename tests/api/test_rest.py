"""The REST API against the real server: every endpoint's success path and its documented
errors (api.md)."""
import json
import os
import subprocess
import sys
import time
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from bopbop_server import BOPBOP, ServerTestCase  # noqa: E402

# Inside every range, but with the ZMP pinned at the sole's front outer corner for the whole
# step no periodic gait exists: the trunk falls over.
INFEASIBLE = {"step_period": 0.5, "step_length": 0.34, "zmp_schedule": [{"until": 1, "x": 0.076, "y": -0.0275}]}


class Rest(ServerTestCase):
    def assertError(self, answer, status, code, field=None):
        got_status, body = answer
        self.assertEqual(got_status, status, body)
        self.assertEqual(body["error"]["code"], code, body)
        self.assertTrue(body["error"]["message"])
        if field is not None:
            self.assertEqual(body["error"].get("field"), field, body)
        return body["error"]

    # --- success paths -------------------------------------------------------------------
    def test_health(self):
        status, body = self.server.json("GET", "/api/health")
        self.assertEqual(status, 200)
        self.assertEqual(body["status"], "ok")
        self.assertTrue(body["version"])
        self.assertTrue(body["session"])

    def test_model_has_what_the_viewer_draws(self):
        status, body = self.server.json("GET", "/api/model")
        self.assertEqual(status, 200)
        names = [link["name"] for link in body["links"]]
        for link in ("pelvis", "trunk", "right_foot", "left_foot", "right_thigh", "pen"):
            self.assertIn(link, names)
        trunk = body["links"][names.index("trunk")]
        self.assertGreater(trunk["mass"], 0)
        self.assertEqual(trunk["visuals"][0]["shape"], "box")
        self.assertEqual(len(trunk["visuals"][0]["size"]), 3)
        self.assertEqual(len(trunk["visuals"][0]["origin"]["orientation"]), 4)
        joints = [j["name"] for j in body["joints"]]
        self.assertIn("right_knee_pitch", joints)
        self.assertEqual(len(joints), 8)
        self.assertGreater(body["sole"]["length"], body["sole"]["width"])
        self.assertGreater(body["mass"], 0)

    def test_get_gait(self):
        status, body = self.server.json("GET", "/api/gait")
        self.assertEqual(status, 200)
        self.assertIn("step_period", body["gait"])
        self.assertTrue(body["summary"]["converged"])
        self.assertIn("mean_power", body["summary"])

    def test_put_gait_partial_body_keeps_other_fields(self):
        _, before = self.server.json("GET", "/api/gait")
        status, body = self.server.json("PUT", "/api/gait", {"step_length": 0.21})
        self.assertEqual(status, 200, body)
        self.assertAlmostEqual(body["gait"]["step_length"], 0.21)
        self.assertEqual(body["gait"]["zmp_schedule"], before["gait"]["zmp_schedule"])
        self.assertTrue(body["summary"]["converged"])
        self.assertEqual(body["status"], "pending")

    def test_solve_json_and_csv(self):
        status, body = self.server.json("POST", "/api/solve?rate=100", {"step_period": 0.8})
        self.assertEqual(status, 200, body)
        self.assertEqual(body["gait"]["step_period"], 0.8)
        self.assertEqual(body["frame"], "support_foot")
        self.assertEqual(len(body["joints"]), 8)
        samples = body["samples"]
        self.assertAlmostEqual(samples["t"][-1], 0.8)
        self.assertEqual(len(samples["t"]), 81)  # 100 Hz over 0.8 s, both ends
        for key in ("q", "qd", "qdd", "torque", "power", "zmp", "com", "pen"):
            self.assertEqual(len(samples[key]), len(samples["t"]), key)
        status, headers, data = self.server.request("POST", "/api/solve", {"step_period": 0.8}, {"Accept": "text/csv"})
        self.assertEqual(status, 200)
        self.assertTrue(headers["content-type"].startswith("text/csv"))
        lines = data.decode().splitlines()
        self.assertTrue(lines[0].startswith("#"))
        header = next(line for line in lines if not line.startswith("#"))
        self.assertIn("q:right_knee_pitch", header.split(","))

    def test_solve_with_an_empty_body_is_the_reference_gait(self):
        status, body = self.server.json("POST", "/api/solve")
        self.assertEqual(status, 200, body)
        self.assertEqual(body["gait"]["step_period"], 0.75)

    def test_sweep_job_progress_then_results(self):
        status, started = self.server.json("POST", "/api/sweeps",
                                           {"parameter": "step_length", "from": 0.15, "to": 0.25, "step": 0.05})
        self.assertEqual(status, 202, started)
        self.assertEqual(started["total"], 3)
        job = self.wait_for_sweep(started["id"])
        self.assertEqual(job["state"], "done")
        self.assertEqual(job["done"], 3)
        self.assertEqual([round(r["gait"]["step_length"], 3) for r in job["results"]], [0.15, 0.2, 0.25])
        self.assertTrue(all(r["summary"]["converged"] for r in job["results"]))
        status, headers, data = self.server.request("GET", "/api/sweeps/" + started["id"],
                                                    headers={"Accept": "text/csv"})
        self.assertEqual(status, 200)
        self.assertTrue(headers["content-type"].startswith("text/csv"))
        rows = data.decode().splitlines()
        self.assertTrue(rows[0].startswith("step_period,step_length,converged,"))
        self.assertEqual(len(rows), 4)
        self.assertEqual(len(rows[1].split(",")), len(rows[0].split(",")))
        status, listing = self.server.json("GET", "/api/sweeps")
        self.assertIn(started["id"], [s["id"] for s in listing["sweeps"]])

    def wait_for_sweep(self, job_id, timeout=60):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            status, job = self.server.json("GET", "/api/sweeps/" + job_id)
            self.assertEqual(status, 200, job)
            if job["state"] != "running":
                return job
            time.sleep(0.05)
        self.fail("sweep %s still running after %d s" % (job_id, timeout))

    def test_sim_pause_resume_speed_reset_push(self):
        status, sim = self.server.json("GET", "/api/sim")
        self.assertEqual(status, 200)
        for key in ("paused", "speed", "step", "support_foot", "time"):
            self.assertIn(key, sim)
        # Each change is answered once applied, with the state then; the next read shows it.
        status, answer = self.server.json("PUT", "/api/sim", {"paused": True})
        self.assertEqual(status, 200, answer)
        self.assertEqual(answer["applied"], {"paused": True})
        self.assertTrue(answer["sim"]["paused"])
        _, paused = self.server.json("GET", "/api/sim")
        self.assertTrue(paused["paused"])
        time.sleep(0.2)
        _, still = self.server.json("GET", "/api/sim")
        self.assertEqual(still["time"], paused["time"])
        self.assertEqual(self.server.json("PUT", "/api/sim", {"paused": False, "speed": 2})[0], 200)
        _, running = self.server.json("GET", "/api/sim")
        self.assertFalse(running["paused"])
        self.assertEqual(running["speed"], 2)
        time.sleep(0.2)
        _, later = self.server.json("GET", "/api/sim")
        self.assertGreater(later["time"], running["time"])
        self.assertEqual(self.server.json("PUT", "/api/sim", {"speed": 1})[0], 200)
        status, answer = self.server.json("POST", "/api/sim/reset")
        self.assertEqual(status, 200, answer)
        self.assertEqual(answer["applied"], "reset")
        _, reset = self.server.json("GET", "/api/sim")
        self.assertLess(reset["time"], later["time"])
        status, body = self.server.json("POST", "/api/sim/push", {"force": [5, 0, 0], "duration": 0.1})
        self.assertEqual(status, 200, body)

    def test_a_change_is_seen_by_the_next_read_on_a_fresh_connection(self):
        """Read your writes (issue 13): after a 2xx answer to a change, a GET on another
        connection never shows the state before it."""
        for k in range(150):
            speed = 1 + (k % 2)
            self.assertEqual(self.server.json("PUT", "/api/sim", {"speed": speed})[0], 200)
            self.assertEqual(self.server.json("GET", "/api/sim")[1]["speed"], speed, "round %d" % k)
        for k in range(20):
            length = 0.2 + 0.01 * (k % 2)
            status, answer = self.server.json("PUT", "/api/gait", {"step_length": length})
            self.assertEqual(status, 200, answer)
            gait = self.server.json("GET", "/api/gait")[1]
            shown = (gait["pending"] or gait)["gait"]["step_length"]
            self.assertEqual(shown, length, "round %d: the gait read after the PUT" % k)
        name = "read-back"
        for k in range(50):
            period = 0.6 + 0.1 * (k % 2)
            self.assertIn(self.server.json("PUT", "/api/presets/" + name, {"step_period": period})[0], (200, 201))
            self.assertEqual(self.server.json("GET", "/api/presets/" + name)[1]["gait"]["step_period"], period)
        self.assertEqual(self.server.request("DELETE", "/api/presets/" + name)[0], 204)
        self.assertEqual(self.server.json("GET", "/api/presets/" + name)[0], 404)

    def test_stats(self):
        status, stats = self.server.json("GET", "/api/stats")
        self.assertEqual(status, 200)
        for module in ("drawer", "motion", "world"):
            self.assertIn("cpu_seconds", stats["director"]["modules"][module])
        for key in ("ticks", "overruns", "mean_solve_time"):
            self.assertIn(key, stats["director"])
        for key in ("clients", "frames_sent", "frames_dropped", "connections", "requests"):
            self.assertIn(key, stats["server"])
        self.assertGreater(stats["director"]["ticks"], 0)

    def test_presets_put_get_list_delete(self):
        status, body = self.server.json("PUT", "/api/presets/slow-walk", {"step_period": 1.0})
        self.assertEqual(status, 201, body)
        self.assertEqual(body["gait"]["step_period"], 1.0)
        self.assertEqual(body["gait"]["step_length"], 0.204)  # the reference value for the absent field
        self.assertEqual(self.server.json("PUT", "/api/presets/slow-walk", {"step_period": 1.1})[0], 200)
        status, body = self.server.json("GET", "/api/presets/slow-walk")
        self.assertEqual((status, body["gait"]["step_period"]), (200, 1.1))
        _, listing = self.server.json("GET", "/api/presets")
        self.assertIn("slow-walk", [p["name"] for p in listing["presets"]])
        status, _, data = self.server.request("DELETE", "/api/presets/slow-walk")
        self.assertEqual((status, data), (204, b""))
        self.assertError(self.server.json("GET", "/api/presets/slow-walk"), 404, "not_found")
        self.assertError(self.server.json("DELETE", "/api/presets/slow-walk"), 404, "not_found")

    def test_openapi_describes_every_route(self):
        status, doc = self.server.json("GET", "/api/openapi.json")
        self.assertEqual(status, 200)
        self.assertTrue(doc["openapi"].startswith("3."))
        expected = {"/api/health": ["get"], "/api/model": ["get"], "/api/gait": ["get", "put"], "/api/solve": ["post"],
                    "/api/sweeps": ["get", "post"], "/api/sweeps/{id}": ["get", "delete"],
                    "/api/optimizations": ["get", "post"], "/api/optimizations/{id}": ["get", "delete"],
                    "/api/sim": ["get", "put"],
                    "/api/sim/reset": ["post"], "/api/sim/push": ["post"], "/api/stats": ["get"],
                    "/api/presets": ["get"], "/api/presets/{name}": ["get", "put", "delete"],
                    "/api/openapi.json": ["get"]}
        for path, methods in expected.items():
            for method in methods:
                self.assertIn(method, doc["paths"].get(path, {}), path)
        gait = doc["components"]["schemas"]["GaitParameters"]
        self.assertEqual(gait["properties"]["step_period"]["minimum"], 0.5)
        self.assertFalse(gait["additionalProperties"])

    # --- errors --------------------------------------------------------------------------
    def test_malformed_json(self):
        self.assertError(self.server.json("PUT", "/api/gait", '{"step_period":', {"Content-Type": "application/json"}),
                         400, "malformed_json")
        self.assertError(self.server.json("PUT", "/api/gait", "[1, 2]", {"Content-Type": "application/json"}),
                         400, "malformed_json")
        self.assertError(self.server.json("PUT", "/api/gait"), 400, "malformed_json")

    def test_wrong_types(self):
        self.assertError(self.server.json("PUT", "/api/gait", {"step_period": "fast"}),
                         400, "invalid_parameter", "step_period")
        self.assertError(self.server.json("PUT", "/api/gait", {"zmp_schedule": [{"until": "end", "x": 0}]}),
                         400, "invalid_parameter", "zmp_schedule[0].until")
        self.assertError(self.server.json("PUT", "/api/sim", {"paused": "yes"}), 400, "invalid_parameter", "paused")
        self.assertError(self.server.json("POST", "/api/sim/push", {"force": 5, "duration": 0.1}),
                         400, "invalid_parameter", "force")

    def test_out_of_range_names_field_and_range(self):
        error = self.assertError(self.server.json("PUT", "/api/gait", {"step_period": -1}),
                                 400, "invalid_parameter", "step_period")
        self.assertIn("between 0.5 and 1.2 s", error["message"])
        self.assertIn("-1", error["message"])
        error = self.assertError(self.server.json("PUT", "/api/sim", {"speed": 9}), 400, "invalid_parameter", "speed")
        self.assertIn("between 0.1 and 4", error["message"])
        self.assertError(self.server.json("POST", "/api/solve?rate=1", {}), 400, "invalid_parameter", "rate")
        self.assertError(self.server.json("POST", "/api/solve", {"zmp_schedule": [{"until": 1, "x": 0.5}]}),
                         400, "invalid_parameter", "zmp_schedule[0].x")

    def test_unknown_fields_are_refused(self):
        self.assertError(self.server.json("PUT", "/api/gait", {"step_period": 0.7, "speed": 1}),
                         400, "invalid_parameter", "speed")
        self.assertError(self.server.json("PUT", "/api/sim", {"pause": True}), 400, "invalid_parameter", "pause")
        self.assertError(self.server.json("POST", "/api/sim/reset", {"now": True}), 400, "invalid_parameter", "now")
        self.assertError(self.server.json("POST", "/api/sweeps",
                                          {"parameter": "step_length", "from": 0.1, "to": 0.2, "step": 0.05, "x": 1}),
                         400, "invalid_parameter", "x")
        self.assertError(self.server.json("POST", "/api/solve?format=csv", {}), 400, "invalid_parameter", "format")

    def test_infeasible_gait_is_422_and_the_walk_goes_on(self):
        _, before = self.server.json("GET", "/api/gait")
        _, sim_before = self.server.json("GET", "/api/sim")
        error = self.assertError(self.server.json("PUT", "/api/gait", INFEASIBLE), 422, "infeasible")
        self.assertIn("periodic", error["message"])
        _, after = self.server.json("GET", "/api/gait")
        # The gait the walk is heading for is unchanged: the one pending, else the one walked. (The
        # walked one alone may move on meanwhile, through the steps of an earlier test's change.)
        self.assertEqual((after["pending"] or after)["gait"], (before["pending"] or before)["gait"])
        time.sleep(0.3)
        _, sim_after = self.server.json("GET", "/api/sim")
        if not sim_before["paused"]:
            self.assertGreater(sim_after["time"], sim_before["time"])
        self.assertError(self.server.json("POST", "/api/solve", INFEASIBLE), 422, "infeasible")

    def test_not_json_is_415(self):
        form = {"Content-Type": "application/x-www-form-urlencoded"}
        self.assertError(self.server.json("PUT", "/api/gait", "step_period=0.7", form), 415, "unsupported_media_type")

    def test_oversize_body_is_413(self):
        big = json.dumps({"step_period": 0.7, "pad": "x" * (65 * 1024)})
        self.assertError(self.server.json("PUT", "/api/gait", big, {"Content-Type": "application/json"}),
                         413, "body_too_large")
        self.assertEqual(self.server.json("GET", "/api/health")[0], 200)

    def test_unknown_paths_are_404(self):
        self.assertError(self.server.json("GET", "/api/nothing"), 404, "not_found")
        self.assertError(self.server.json("GET", "/api/gait/extra"), 404, "not_found")
        self.assertError(self.server.json("GET", "/api/sweeps/999999"), 404, "not_found")
        self.assertError(self.server.json("GET", "/no-such-page.html"), 404, "not_found")

    def test_wrong_methods_are_405(self):
        status, headers, data = self.server.request("DELETE", "/api/gait")
        self.assertEqual(status, 405)
        self.assertEqual(headers["allow"], "GET, PUT")
        self.assertEqual(json.loads(data)["error"]["code"], "method_not_allowed")
        self.assertError(self.server.json("POST", "/api/health"), 405, "method_not_allowed")
        self.assertError(self.server.json("POST", "/index.html"), 405, "method_not_allowed")

    def test_sweep_limits(self):
        self.assertError(self.server.json("POST", "/api/sweeps",
                                          {"parameter": "step_period", "from": 0.5, "to": 1.2, "step": 0.0001}),
                         400, "invalid_parameter", "step")
        self.assertError(self.server.json("POST", "/api/sweeps",
                                          {"parameter": "step_period", "from": 0.1, "to": 1.0, "step": 0.1}),
                         400, "invalid_parameter", "from")
        self.assertError(self.server.json("POST", "/api/sweeps",
                                          {"parameter": "speed", "from": 0.5, "to": 1.0, "step": 0.1}),
                         400, "invalid_parameter", "parameter")
        self.assertError(self.server.json("POST", "/api/sweeps", {"parameter": "step_period", "from": 0.5}),
                         400, "invalid_parameter", "to")
        big = {"parameter": "step_period", "from": 0.5, "to": 1.2, "step": 0.0036}  # 195 points
        ids = []
        for _ in range(2):
            status, body = self.server.json("POST", "/api/sweeps", big)
            self.assertEqual(status, 202, body)
            ids.append(body["id"])
        self.assertError(self.server.json("POST", "/api/sweeps", big), 429, "too_many_sweeps")
        for job_id in ids:
            self.assertEqual(self.server.json("DELETE", "/api/sweeps/" + job_id)[0], 202)
        for job_id in ids:
            self.assertIn(self.wait_for_sweep(job_id)["state"], ("cancelled", "done"))

    def test_preset_names_are_checked(self):
        self.assertError(self.server.json("PUT", "/api/presets/bad.name", {}), 400, "invalid_parameter", "name")
        self.assertError(self.server.json("PUT", "/api/presets/" + "a" * 65, {}), 400, "invalid_parameter", "name")
        self.assertError(self.server.json("GET", "/api/presets/%2e%2e"), 400, "invalid_parameter", "name")
        self.assertError(self.server.json("PUT", "/api/presets/ok", {"step_period": 3}),
                         400, "invalid_parameter", "step_period")


class ServedBody(ServerTestCase):
    """`bopbop serve --body`: the server draws, solves and walks the body it was given, the one
    `bopbop solve --body` solves (the CLI is the independent path here)."""

    server_options = {"extra": ["--body", "height=1.6,mass=60"]}

    def test_the_model_the_solves_and_the_walk_are_the_given_body(self):
        status, model = self.server.json("GET", "/api/model")
        self.assertEqual(status, 200)
        self.assertAlmostEqual(model["mass"], 60.0, places=9)
        self.assertIn("height=1.6 m mass=60 kg", model["description"])
        status, solved = self.server.json("POST", "/api/solve", {})
        self.assertEqual(status, 200, solved)
        cli = subprocess.run([BOPBOP, "solve", "--body", "height=1.6,mass=60"], capture_output=True, check=True)
        expected = json.loads(cli.stdout)["summary"]
        for field in ("mean_power", "peak_power", "energy_per_step", "trunk_roll_max"):
            self.assertEqual(solved["summary"][field], expected[field], field)
        ws = self.server.websocket()
        try:
            frames = [m for _, m in ws.messages(1.0, "state")]
        finally:
            ws.close()
        self.assertTrue(frames)
        # The pen at the top of the trunk: 0.818 H above the sole standing, 1.31 m for this body
        # (0.82 m for the reference); walking, the knees bend it a few centimetres lower.
        self.assertGreater(min(f["pen"][2] for f in frames), 1.2)


if __name__ == "__main__":
    unittest.main(verbosity=2)
