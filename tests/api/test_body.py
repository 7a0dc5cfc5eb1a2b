"""PUT /api/body against the real server (docs/api.md, "Body"): the body changed while serving is
the one the live walk, the solves, the model and the /ws hello follow; what `bopbop solve --body`
solves in a process of its own is what POST /api/solve solves after the change; bodies that
cannot walk, or cannot be made, are refused with the reason and change nothing; a recording
running holds the body; presets keep the body with the gait; a controller in charge is let go."""
import json
import os
import subprocess
import sys
import time
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from bopbop_server import BOPBOP, SOURCE, ServerTestCase  # noqa: E402

TALL = {"height": 1.6, "mass": 60}
REFERENCE = {"height": 1.0, "mass": 30.0}


class Body(ServerTestCase):
    def put_body(self, request):
        return self.server.json("PUT", "/api/body", request)

    def tearDown(self):
        self.assertEqual(self.put_body({"parameters": {}})[0], 200)  # each test starts on the reference

    def wait_walking(self, seconds):
        """The live walk's status once it has walked `seconds` since its (re)start."""
        for _ in range(200):
            sim = self.server.json("GET", "/api/sim")[1]
            if sim["time"] >= seconds:
                return sim
            time.sleep(0.05)
        self.fail("the walk did not reach %s s: %s" % (seconds, sim))

    def test_the_walk_the_model_the_solves_and_the_hello_follow_the_new_body(self):
        viewer = self.server.websocket()
        self.assertEqual(viewer.recv_json()["body"], self.server.json("GET", "/api/body")[1]["revision"])
        status, body = self.put_body({"parameters": TALL})
        self.assertEqual(status, 200, body)
        self.assertEqual(body["parameters"], TALL)
        self.assertAlmostEqual(body["mass"], 60.0, places=9)
        # Every /ws client is greeted again with the new revision: the page loads again for it.
        hellos = [m for _, m in viewer.messages(0.5, "hello")]
        self.assertEqual([h["body"] for h in hellos], [body["revision"]])
        viewer.close()
        model = self.server.json("GET", "/api/model")[1]
        self.assertEqual((model["revision"], model["mass"]), (body["revision"], 60.0))
        # The walk starts again on it, from the start, and walks.
        sim = self.wait_walking(2.0)
        self.assertEqual(sim["walk"], "walking")
        self.assertLess(sim["time"], 10.0)
        # A solve over REST is the new body's: the CLI, in a process of its own, solves the same.
        cli = subprocess.run([BOPBOP, "solve", "--body", "height=1.6,mass=60", "--models",
                              os.path.join(SOURCE, "models"), "--format", "json"],
                             capture_output=True, text=True, check=True)
        expected = json.loads(cli.stdout)["summary"]
        solved = self.server.json("POST", "/api/solve", {})[1]["summary"]
        for key in ("mean_power", "energy_per_metre", "peak_power"):
            self.assertAlmostEqual(solved[key], expected[key], delta=1e-9 * abs(expected[key]), msg=key)
        # The URDF served is the one `bopbop body` writes for these parameters.
        urdf = subprocess.run([BOPBOP, "body", "--body", "height=1.6,mass=60", "--models",
                               os.path.join(SOURCE, "models")], capture_output=True, text=True, check=True).stdout
        status, _, served = self.server.request("GET", "/api/body/urdf")
        self.assertEqual((status, served.decode()), (200, urdf))

    def test_bodies_that_cannot_walk_or_be_made_are_refused_with_the_reason_and_change_nothing(self):
        before = self.server.json("GET", "/api/body")[1]
        model = self.server.request("GET", "/api/model")[2]
        cases = [({"parameters": {"height": 9}}, 400, "height", "0.3"),
                 ({"parameters": {"hip_width": 0.3}}, 422, "", "cannot walk"),  # the trunk rolls past its limit
                 # A 50 mm foot: the schedule's ZMP 35 mm ahead of the sole's centre is off it.
                 ({"parameters": {"height": 0.5, "foot_length": 0.05}}, 422, "", "cannot walk"),
                 ({"parameters": {"knee": 1}}, 400, "knee", "unknown field"),
                 ({"urdf": "<robot name='x'/>"}, 422, "urdf", "right_ankle_pitch"),
                 ({"urdf": 3}, 400, "urdf", "string"),
                 ({"parameters": {}, "urdf": "<robot/>"}, 400, "", "one of them"),
                 ({"parameters": {}, "gait": {"step_period": 9}}, 400, "step_period", "0.5")]
        for request, code, field, words in cases:
            with self.subTest(request=request):
                status, answer = self.put_body(request)
                self.assertEqual(status, code, answer)
                if field:
                    self.assertEqual(answer["error"]["field"], field)
                self.assertIn(words, answer["error"]["message"])
                self.assertEqual(self.server.json("GET", "/api/body")[1], before)
                self.assertEqual(self.server.request("GET", "/api/model")[2], model)

    def test_a_running_recording_holds_the_body(self):
        self.assertEqual(self.server.json("POST", "/api/recorder/start", {"name": "held"})[0], 200)
        before = self.server.json("GET", "/api/body")[1]
        status, answer = self.put_body({"parameters": TALL})
        self.assertEqual((status, answer["error"]["code"]), (409, "recording_running"))
        self.assertEqual(self.server.json("GET", "/api/body")[1], before)
        for _ in range(100):  # a recording of no frame is not kept: one frame at least (60 a second)
            if self.server.json("GET", "/api/recorder")[1]["frames"] > 0:
                break
            time.sleep(0.05)
        self.assertEqual(self.server.json("POST", "/api/recorder/stop")[0], 201)
        self.assertEqual(self.put_body({"parameters": TALL})[0], 200)

    def test_presets_keep_the_body_and_a_body_change_can_walk_one(self):
        self.assertEqual(self.put_body({"parameters": TALL})[0], 200)
        self.assertIn(self.server.json("PUT", "/api/presets/tall", {"step_length": 0.25})[0], (200, 201))
        preset = self.server.json("GET", "/api/presets/tall")[1]
        self.assertEqual(preset["body"], {"parameters": TALL})
        self.assertTrue(preset["same_body"])
        self.assertEqual(self.put_body({"parameters": {}})[0], 200)
        preset = self.server.json("GET", "/api/presets/tall")[1]
        self.assertFalse(preset["same_body"])
        listed = {p["name"]: p for p in self.server.json("GET", "/api/presets")[1]["presets"]}
        self.assertFalse(listed["tall"]["same_body"])
        # What the page's Load does with it: the preset's body, walking the preset's gait.
        status, body = self.put_body(dict(preset["body"], gait=preset["gait"]))
        self.assertEqual(status, 200, body)
        self.assertEqual(body["gait"]["gait"]["step_length"], 0.25)
        self.assertEqual(self.server.json("GET", "/api/gait")[1]["gait"]["step_length"], 0.25)
        self.assertTrue(self.server.json("GET", "/api/presets/tall")[1]["same_body"])
        # A preset saved with a body of its own keeps that one, made first.
        status, answer = self.server.json("PUT", "/api/presets/bad", {"body": {"parameters": {"height": 9}}})
        self.assertEqual((status, answer["error"]["field"]), (400, "height"))
        self.assertEqual(self.server.json("GET", "/api/presets/bad")[0], 404)
        self.server.json("DELETE", "/api/presets/tall")

    def test_a_controller_in_charge_is_let_go_when_the_body_changes(self):
        c = self.server.websocket(path="/controller")
        c.send(0x1, json.dumps({"type": "hello", "timing": "real-time"}).encode())
        self.assertEqual(c.recv_json()["type"], "welcome")
        self.assertEqual(self.put_body({"parameters": TALL})[0], 200)
        message = c.recv_json()
        while message["type"] == "readings":
            message = c.recv_json()
        self.assertEqual((message["type"], message["reason"]), ("refused", "the body changed"))
        self.assertEqual(self.server.json("GET", "/api/sim")[1]["controller"]["in_charge"], "built-in")
        # The place is free: a hello takes charge on the new body.
        c.send(0x1, json.dumps({"type": "hello", "timing": "real-time"}).encode())
        self.assertEqual(c.recv_json()["type"], "welcome")
        c.close()


if __name__ == "__main__":
    unittest.main(verbosity=2)
