"""/controller, the external controllers' WebSocket endpoint, against the real server with the
tests' own WebSocket client (docs/api.md, "External controllers"): taking charge, the readings at
each control instant, answers, refusals that hand the torques back to the built-in control, one
controller at a time, misses in real time, the same noise again for the same seed, the access
token, a fall told, and examples/controller.py walking the robot."""
import json
import math
import os
import re
import subprocess
import sys
import threading
import time
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from bopbop_server import SOURCE, Server, ServerTestCase  # noqa: E402

JOINTS = ["right_ankle_pitch", "right_knee_pitch", "right_hip_pitch", "left_ankle_pitch", "left_knee_pitch",
          "left_hip_pitch", "waist_pitch", "waist_roll"]
LOCK_STEP_TIMEOUT = 2.0  # s, ControllerEndpoint::kLockStepTimeout: a silent lock-step controller is let go then


class Controller:
    """A controller over the tests' WebSocket client: JSON in, JSON out."""

    def __init__(self, server, query=""):
        self.ws = server.websocket(path="/controller" + query)
        assert self.ws.status == 101, self.ws.status

    def send(self, message):
        self.ws.send(0x1, (message if isinstance(message, str) else json.dumps(message)).encode())

    def receive(self, type_=None):
        while True:
            message = self.ws.recv_json()
            if type_ is None or message["type"] == type_ or message["type"] == "refused":
                return message

    def hello(self, **settings):
        self.send(dict({"type": "hello"}, **settings))
        return self.receive()

    def answer(self, readings, torque=None):
        self.send({"type": "torques", "seq": readings["seq"], "torque": torque or {}})

    def close(self):
        self.ws.close()


class ExternalController(ServerTestCase):
    def setUp(self):
        # Run last, after each controller's close: a test that fails part way leaves the built-in
        # control in charge for the next one.
        self.addCleanup(self.wait_for_built_in)

    def controller(self):
        c = Controller(self.server)
        self.addCleanup(c.close)
        return c

    def sim(self):
        return self.server.json("GET", "/api/sim")[1]

    def wait_for_built_in(self, released=""):
        """The status once the built-in control has taken charge back for a reason with `released`
        in it (the status is published once a display tick, after the readings that tick sent)."""
        for _ in range(100):
            controller = self.sim()["controller"]
            if controller["in_charge"] == "built-in" and released in controller["released"]:
                return controller
            time.sleep(0.05)
        self.fail("the built-in control did not take charge back for %r: %s" % (released, controller))

    def test_lock_step_readings_come_every_control_period_and_answers_are_counted(self):
        viewer = self.server.websocket()
        c = self.controller()
        welcome = c.hello(rate=250, timing="lock-step")
        self.assertEqual(welcome["type"], "welcome", welcome)
        self.assertEqual(welcome["joints"], JOINTS)
        self.assertEqual((welcome["rate"], welcome["timing"], welcome["torque_limit"]), (250, "lock-step", 500))
        times = []
        for _ in range(100):
            r = c.receive("readings")
            self.assertEqual(set(r["q"]), set(JOINTS))
            self.assertEqual(set(r["reference"]["torque"]), set(JOINTS))
            self.assertEqual(len(r["imu"]["orientation"]), 4)
            self.assertAlmostEqual(math.sqrt(sum(x * x for x in r["imu"]["orientation"])), 1.0, places=9)
            self.assertGreater(r["sole"]["normal_force"], 100.0)  # N: it stands on the sole
            times.append(r["time"])
            c.answer(r, {"waist_pitch": 0.0})
        for a, b in zip(times, times[1:]):
            self.assertAlmostEqual(b - a, 1 / 250, places=9)
        status = self.sim()["controller"]
        self.assertEqual(status["in_charge"], "external")
        self.assertEqual((status["timing"], status["rate"], status["feedback"]), ("lock-step", 250, True))
        # The status is published once a display tick: up to a tick's instants (17 ms at 250 Hz) behind.
        self.assertGreaterEqual(status["answers"], 95)
        c.close()
        self.wait_for_built_in("the controller disconnected")
        # The frames the page draws said who was in charge meanwhile.
        frames = [m for _, m in viewer.messages(0.5, "state")]
        self.assertIn("external", [f["controller"] for f in frames])
        self.assertEqual(frames[-1]["controller"], "built-in")
        viewer.close()

    def test_one_controller_at_a_time_and_the_place_is_taken_by_a_hello(self):
        silent = self.controller()  # connected, says nothing: holds nothing
        first = self.controller()
        self.assertEqual(first.hello()["type"], "welcome")
        second = self.controller()
        refused = second.hello()
        self.assertEqual(refused["type"], "refused")
        self.assertIn("another controller is in charge", refused["reason"])
        silent.close()
        first.answer(first.receive("readings"))
        self.assertEqual(first.receive("readings")["type"], "readings")  # the first one stays in charge
        second.close()
        first.close()
        self.wait_for_built_in()

    def test_bad_answers_are_refused_with_the_reason_and_the_built_in_control_takes_over(self):
        cases = [("not json", "", "JSON object"),
                 ('{"type": "torques", "seq": %d, "torque": {"waist_pitch": NaN}}', "", "JSON object"),
                 ('{"type": "torques", "seq": %d, "torque": {"waist_pitch": 1e4}}', "torque.waist_pitch",
                  "-500 to 500"),
                 ('{"type": "torques", "seq": %d, "torque": {"neck": 1}}', "torque.neck", "no joint neck"),
                 ('{"type": "torques", "torque": {}}', "seq", "seq"),
                 ('{"type": "hello"}', "type", "torques")]
        for text, field, words in cases:
            with self.subTest(text=text):
                c = self.controller()
                self.assertEqual(c.hello()["type"], "welcome")
                r = c.receive("readings")
                c.send(text % r["seq"] if "%d" in text else text)
                refused = c.receive("refused")
                self.assertEqual(refused["field"], field)
                self.assertIn(words, refused["reason"])
                self.wait_for_built_in(words)
                self.assertEqual(self.sim()["walk"], "walking")
                c.close()

    def test_a_hello_out_of_range_is_refused_naming_the_field_and_changes_nothing(self):
        for settings, field in (({"rate": 300}, "rate"), ({"rate": 10}, "rate"), ({"timing": "soon"}, "timing"),
                                ({"noise": {"cop": -1}}, "noise.cop"), ({"noise": {"gps": 1}}, "noise.gps"),
                                ({"feedback": "no"}, "feedback")):
            with self.subTest(settings=settings):
                c = self.controller()
                refused = c.hello(**settings)
                self.assertEqual(refused["type"], "refused")
                self.assertEqual(refused["field"], field)
                self.assertEqual(self.sim()["controller"]["in_charge"], "built-in")
                c.close()

    def test_real_time_deadlines_missed_are_counted_and_the_walk_goes_on(self):
        c = self.controller()
        self.assertEqual(c.hello(rate=200, timing="real-time", on_miss="built-in")["type"], "welcome")
        c.ws.messages(1.0)  # readings, never answered
        status = self.sim()
        self.assertEqual(status["controller"]["in_charge"], "external")
        self.assertGreater(status["controller"]["misses"], 50)  # 200 Hz for about a second
        self.assertEqual(status["walk"], "walking")
        c.close()
        self.wait_for_built_in()

    def test_the_same_seed_reads_the_same_noise_after_a_reset(self):
        def run():
            c = self.controller()
            welcome = c.hello(rate=100, noise={"encoder_angle": 0.001, "cop": 0.002, "imu_rate": 0.05, "seed": 42})
            self.assertEqual(welcome["noise"]["seed"], 42)
            # The reset is answered once the Director takes it, which in lock-step waits for this
            # controller's answers: it goes from another thread while they are sent.
            reset = threading.Thread(target=lambda: self.server.json("POST", "/api/sim/reset"))
            reset.start()
            r = c.receive("readings")
            while r["time"] != 0.0:  # the readings of the reset walk begin at t = 0
                c.answer(r)
                r = c.receive("readings")
            seen = []
            for _ in range(50):
                seen.append((r["time"], r["q"], r["sole"]["cop"], r["imu"]["rate"]))
                c.answer(r)
                r = c.receive("readings")
            reset.join()  # answered at the end of the tick that took it, which needed these answers
            c.close()
            self.wait_for_built_in()
            return seen
        first, second = run(), run()
        self.assertEqual(first, second)
        self.assertNotEqual(first[5][1], first[5][1] | {"right_knee_pitch": 0})  # noise is in them

    def test_a_fall_is_told_to_the_controller(self):
        c = self.controller()
        self.assertEqual(c.hello(rate=100, timing="real-time")["type"], "welcome")
        status, _ = self.server.json("POST", "/api/sim/push", {"force": [400, 0, 0], "duration": 0.5})
        self.assertEqual(status, 200)  # real time: the walk goes on unanswered, so this is not held up
        fell = c.receive("fell")
        self.assertEqual(fell["type"], "fell")
        # The status is published once a display tick, after the tick whose instant told the fall.
        for _ in range(100):
            reason = self.sim()["tipping_reason"]
            if reason:
                break
            time.sleep(0.05)
        self.assertEqual(fell["reason"], reason)
        c.close()
        self.assertEqual(self.server.json("POST", "/api/sim/reset")[0], 200)
        self.wait_for_built_in()

    def test_clients_that_vanish_mid_exchange_or_flood_garbage_leave_the_server_serving(self):
        def vanish(k):
            c = Controller(self.server)
            c.send({"type": "hello", "rate": 1000, "timing": "lock-step" if k % 2 else "real-time"})
            if k % 3 == 0:
                for _ in range(50):
                    c.send(os.urandom(64).hex())  # text, not JSON
            c.ws.sock.close()  # no close handshake, perhaps while the Director waits for its answer
        threads = [threading.Thread(target=vanish, args=(k,)) for k in range(24)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        self.wait_for_built_in()
        status, sim = self.server.json("GET", "/api/sim")
        self.assertEqual((status, sim["walk"]), (200, "walking"))
        c = self.controller()  # and the place is free for the next one
        self.assertEqual(c.hello()["type"], "welcome")
        c.answer(c.receive("readings"))
        c.close()
        self.wait_for_built_in()
        self.assertIsNone(self.server.process.poll())

    def test_the_example_controller_walks_the_robot_in_lock_step(self):
        # Each law at its rate: assist at --rate's 200 Hz, recovery at its own 1 kHz with the feedback off.
        for law, seconds, readings in (("assist", 5, 1001), ("recovery", 3, 3001)):
            with self.subTest(law=law):
                result = subprocess.run(["/usr/bin/python3", os.path.join(SOURCE, "examples", "controller.py"),
                                         "--url", "ws://127.0.0.1:%d/controller" % self.server.port, "--seconds",
                                         str(seconds), "--law", law], capture_output=True, text=True, timeout=120)
                self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
                seen = re.match(r"(\d+) readings over %d\.00 s simulated" % seconds, result.stdout)
                self.assertIsNotNone(seen, result.stdout)
                # One reading a control period, give or take the last: the stop compares summed times.
                self.assertLessEqual(abs(int(seen.group(1)) - readings), 1, result.stdout)
                self.wait_for_built_in()


class ControllerWithAToken(unittest.TestCase):
    def test_taking_charge_needs_the_token(self):
        server = Server(extra=["--token", "secret-token-1"]).start()
        try:
            c = Controller(server)
            refused = c.receive()
            self.assertEqual((refused["type"], refused["field"]), ("refused", "token"))
            c.close()
            c = Controller(server, "?token=secret-token-1")
            self.assertEqual(c.hello()["type"], "welcome")
            c.close()
        finally:
            server.stop()


class ControllerWhenTheServerStops(unittest.TestCase):
    @staticmethod
    def stop_time(server):
        started = time.monotonic()
        status = server.stop()
        return status, time.monotonic() - started

    def test_a_silent_lock_step_controller_does_not_hold_the_server_up(self):
        status, alone = self.stop_time(Server().start())  # how long a stop takes here, with no controller
        self.assertEqual(status, 0)
        server = Server().start()
        c = Controller(server)
        self.assertEqual(c.hello(timing="lock-step")["type"], "welcome")
        c.receive("readings")  # and never answered: the Director waits in the exchange
        status, held = self.stop_time(server)
        self.assertEqual(status, 0)
        # The stop releases the controller first: without that, the loop's join would wait out the
        # rest of the lock-step timeout on top of a stop's own time.
        self.assertLess(held, alone + 0.5 * LOCK_STEP_TIMEOUT, (held, alone))
        c.ws.sock.close()


if __name__ == "__main__":
    unittest.main(verbosity=2)
