"""The live walk as a person uses it over REST and /ws, in sequence (docs/online.md, docs/api.md):
a gait change that arrives and keeps walking, a push that tips BopBop and the fall said in words,
a gait applied while fallen that starts from a reset, `?from=reset`, a fallen walk nobody watches
that starts again by itself (`serve --auto-reset`), and the presets event that lets pages follow
each other's saves. Against the real server (tests/support/bopbop_server.py)."""
import os
import sys
import time
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "support"))
from bopbop_server import Server, ServerTestCase  # noqa: E402

# A push far beyond what the balance takes (docs/online.md's table: a few N·s): 300 N for 0.1 s,
# 30 N·s sideways on the 30 kg robot.
TOPPLING_PUSH = {"force": [0, 300, 0], "duration": 0.1}
# A change across the accepted ranges, from the paper's reference step (0.75 s, 0.204 m).
LONG_SLOW_STEP = {"step_period": 1.0, "step_length": 0.3}
# Real seconds to wait for what the walk does in simulated seconds at speed 1, with room for a
# loaded machine: a planned change takes a few steps, a fall about a second.
WALK_WAIT = 60


def sim_when(server, what, condition, timeout=WALK_WAIT, every=0.05):
    """Polls GET /api/sim until its body meets `condition` and returns that body; fails naming `what`."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        status, sim = server.json("GET", "/api/sim")
        if status == 200 and condition(sim):
            return sim
        time.sleep(every)
    raise AssertionError("timed out after %g s waiting for %s" % (timeout, what))


def next_event(ws, type_, condition=lambda m: True, timeout=WALK_WAIT):
    """The next /ws message of `type_` that meets `condition`, skipping frames and other events."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        message = ws.recv_json()
        if message.get("type") == type_ and condition(message):
            return message
    raise AssertionError("no %s event within %g s" % (type_, timeout))


class Session(ServerTestCase):
    """One person's session: tweak, watch, push, fall, apply while fallen, start again."""

    def sim(self):
        status, body = self.server.json("GET", "/api/sim")
        self.assertEqual(status, 200)
        return body

    def gait(self):
        status, body = self.server.json("GET", "/api/gait")
        self.assertEqual(status, 200)
        return body

    def test_change_push_fall_and_start_again(self):
        ws = self.server.websocket(timeout=WALK_WAIT)
        self.addCleanup(ws.close)

        # A large change is planned and walked ahead, then arrives; BopBop keeps walking.
        status, answer = self.server.json("PUT", "/api/gait", LONG_SLOW_STEP)
        self.assertEqual(status, 200, answer)
        self.assertEqual(answer["status"], "pending")
        self.assertGreaterEqual(answer["steps"], 1)
        arrived = next_event(ws, "gait", lambda m: m.get("status") == "walking" and m.get("steps_left") == 0)
        self.assertGreater(arrived["step"], 0)
        live = self.gait()
        self.assertEqual(live["gait"]["step_period"], LONG_SLOW_STEP["step_period"])
        self.assertEqual(live["gait"]["step_length"], LONG_SLOW_STEP["step_length"])
        self.assertIsNone(live["pending"])
        walking = self.sim()
        self.assertEqual(walking["walk"], "walking")
        self.assertIsNone(walking["fall"])
        self.assertEqual(walking["pending_steps"], 0)

        # A push it cannot take: the fall is announced and said in words, then the robot lies.
        status, body = self.server.json("POST", "/api/sim/push", TOPPLING_PUSH)
        self.assertEqual(status, 200, body)
        fall = next_event(ws, "fall")
        self.assertIn(fall["foot"], ("left", "right"))
        self.assertGreater(fall["beyond"], 0)
        self.assertIn("mm", fall["message"])
        self.assertIn(fall["foot"], fall["message"])
        lying = sim_when(self.server, "the walk to be fallen", lambda s: s["walk"] == "fallen")
        self.assertTrue(lying["tipping"])
        self.assertEqual(lying["fall"]["message"], fall["message"])
        self.assertIsNone(lying["auto_reset_in"], "a client watches: no reset is counted down")
        time.sleep(0.3)
        self.assertEqual(self.sim()["time"], lying["time"], "the time stops once BopBop lies")

        # A gait applied while fallen starts from a reset, and says so.
        status, answer = self.server.json("PUT", "/api/gait", {"step_period": 0.8})
        self.assertEqual(status, 200, answer)
        self.assertEqual(answer["status"], "walking")
        self.assertIn("from the start", answer["applies"])
        self.assertIn("fallen", answer["applies"])
        restarted = self.sim()
        self.assertEqual(restarted["walk"], "walking")
        self.assertIsNone(restarted["fall"])
        self.assertLess(restarted["time"], lying["time"])
        self.assertEqual(self.gait()["gait"]["step_period"], 0.8)
        again = sim_when(self.server, "the time to run again", lambda s: s["time"] > restarted["time"])
        self.assertEqual(again["walk"], "walking")

    def test_a_model_error_set_on_the_live_walk_is_walked_shown_and_cleared(self):
        heavy = [{"link": "trunk", "mass_scale": 1.15, "com_shift": [0.02, 0, 0]}]
        self.assertEqual(self.server.json("POST", "/api/sim/reset")[0], 200)
        status, answer = self.server.json("PUT", "/api/sim", {"mismatch": heavy})
        self.assertEqual(status, 200, answer)
        # The mismatch is read back as taken, the inertia scale filled in from the mass's.
        self.assertEqual(answer["sim"]["mismatch"], [dict(heavy[0], inertia_scale=1.15)])
        self.assertEqual(self.sim()["mismatch"], answer["sim"]["mismatch"])  # read your writes
        walked = sim_when(self.server, "three steps on the heavier trunk", lambda s: s["step"] >= 3 or s["tipping"])
        self.assertEqual(walked["walk"], "walking", walked["tipping_reason"])
        for bad, field in (([{"link": "tail"}], "mismatch[0].link"),
                           ([{"link": "trunk", "mass_scale": 3}], "mismatch[0].mass_scale"),
                           ([{"link": "trunk", "com_shift": [0, 0, 0.5]}], "mismatch[0].com_shift[2]"),
                           ({"link": "trunk"}, "mismatch")):
            status, error = self.server.json("PUT", "/api/sim", {"mismatch": bad, "speed": 2})
            self.assertEqual(status, 400, error)
            self.assertEqual(error["error"]["field"], field)
            self.assertEqual(self.sim()["speed"], 1)  # nothing of the refused change is taken
        self.assertEqual(self.sim()["mismatch"], answer["sim"]["mismatch"])
        status, cleared = self.server.json("PUT", "/api/sim", {"mismatch": []})
        self.assertEqual(status, 200, cleared)
        self.assertEqual(cleared["sim"]["mismatch"], [])

    def test_sensor_noise_set_on_the_live_walk_is_walked_shown_and_cleared(self):
        noise = {"encoder_angle": 0.0005, "encoder_rate": 0.005, "cop": 0.002, "seed": 9}
        self.assertEqual(self.server.json("POST", "/api/sim/reset")[0], 200)
        status, answer = self.server.json("PUT", "/api/sim", {"noise": noise})
        self.assertEqual(status, 200, answer)
        self.assertEqual({k: answer["sim"]["noise"][k] for k in noise}, noise)
        self.assertEqual(answer["sim"]["noise"]["imu_rate"], 0.0)  # the fields not given are no noise
        self.assertEqual(self.sim()["noise"], answer["sim"]["noise"])  # read your writes
        walked = sim_when(self.server, "three steps on noisy sensors", lambda s: s["step"] >= 3 or s["tipping"])
        self.assertEqual(walked["walk"], "walking", walked["tipping_reason"])
        for bad, field in (({"cop": 1}, "noise.cop"), ({"gps": 1}, "noise.gps"), ({"seed": -1}, "noise.seed"),
                           ([0.1], "noise")):
            status, error = self.server.json("PUT", "/api/sim", {"noise": bad, "speed": 2})
            self.assertEqual(status, 400, error)
            self.assertEqual(error["error"]["field"], field)
            self.assertEqual(self.sim()["speed"], 1)  # nothing of the refused change is taken
        self.assertEqual(self.sim()["noise"], answer["sim"]["noise"])
        status, cleared = self.server.json("PUT", "/api/sim", {"noise": None})
        self.assertEqual(status, 200, cleared)
        self.assertIsNone(cleared["sim"]["noise"])

    def test_from_reset_starts_the_new_gait_now(self):
        before = sim_when(self.server, "some walking", lambda s: s["time"] > 0.5)
        status, answer = self.server.json("PUT", "/api/gait?from=reset", {"step_length": 0.25})
        self.assertEqual(status, 200, answer)
        self.assertEqual(answer["status"], "walking")
        self.assertIn("from=reset", answer["applies"])
        self.assertEqual(self.gait()["gait"]["step_length"], 0.25)
        self.assertLess(self.sim()["time"], before["time"])

    def test_from_other_than_reset_is_refused_and_changes_nothing(self):
        gait = self.gait()["gait"]
        status, body = self.server.json("PUT", "/api/gait?from=later", {"step_length": 0.21})
        self.assertEqual(status, 400, body)
        self.assertEqual(body["error"]["field"], "from")
        self.assertIn("reset", body["error"]["message"])
        self.assertEqual(self.gait()["gait"], gait)

    def test_presets_event_follows_saves_and_deletes(self):
        ws = self.server.websocket(timeout=WALK_WAIT)
        self.addCleanup(ws.close)
        status, _ = self.server.json("PUT", "/api/presets/followed", {"step_period": 0.6})
        self.assertEqual(status, 201)
        saved = next_event(ws, "presets", lambda m: m["name"] == "followed")
        self.assertEqual(saved["change"], "saved")
        self.assertEqual(saved["gait"]["step_period"], 0.6)
        self.assertEqual(self.server.json("GET", "/api/presets/followed")[1]["gait"], saved["gait"])
        status, _, _ = self.server.request("DELETE", "/api/presets/followed")
        self.assertEqual(status, 204)
        deleted = next_event(ws, "presets")
        self.assertEqual((deleted["change"], deleted["name"]), ("deleted", "followed"))
        self.assertNotIn("gait", deleted)
        self.assertEqual(self.server.request("GET", "/api/presets/followed")[0], 404)


class AutoReset(unittest.TestCase):
    """A fallen walk nobody watches starts again after `--auto-reset` seconds."""

    AUTO_RESET = 1  # s

    def setUp(self):
        self.server = Server(extra=["--auto-reset", str(self.AUTO_RESET)]).start()
        self.addCleanup(self.server.stop)

    def test_unwatched_fall_resets_itself(self):
        ws = self.server.websocket(timeout=WALK_WAIT)
        self.assertEqual(self.server.json("POST", "/api/sim/push", TOPPLING_PUSH)[0], 200)
        next_event(ws, "fall")
        fallen = sim_when(self.server, "the walk to be fallen", lambda s: s["walk"] == "fallen")
        self.assertIsNone(fallen["auto_reset_in"])
        ws.close()
        counting = sim_when(self.server, "the count-down", lambda s: s["auto_reset_in"] is not None, timeout=10)
        self.assertLessEqual(counting["auto_reset_in"], self.AUTO_RESET)
        self.assertEqual(counting["walk"], "fallen")
        walking = sim_when(self.server, "the reset", lambda s: s["walk"] == "walking", timeout=10 + self.AUTO_RESET)
        self.assertIsNone(walking["fall"])
        self.assertIsNone(walking["auto_reset_in"])
        self.assertLess(walking["time"], fallen["time"])

    def test_out_of_range_flag_is_refused_naming_it(self):
        server = Server(extra=["--auto-reset", "0"])
        with self.assertRaises(RuntimeError) as refused:
            server.start()
        self.assertIn("auto-reset", str(refused.exception))


if __name__ == "__main__":
    unittest.main()
