"""The WebSocket stream against the real server: the hello, state frames at the display rate,
a gait change taken at the next step boundary, announcements, a client that never reads, and
the close on stop (api.md "WebSocket: /ws")."""
import os
import signal
import sys
import time
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from bopbop_server import Server, ServerTestCase  # noqa: E402


def step_durations(frames):
    """Simulation time between successive step changes: {step index: duration (s)}."""
    starts, previous = {}, None
    for _, frame in frames:
        if previous is not None and frame["step"] != previous:
            starts[frame["step"]] = frame["time"]
        previous = frame["step"]
    steps = sorted(starts)
    return {k: starts[k + 1] - starts[k] for k in steps if k + 1 in starts}


class Stream(ServerTestCase):
    def setUp(self):
        self.server.json("PUT", "/api/sim", {"paused": False, "speed": 1})

    def test_hello_then_state_frames_at_the_display_rate(self):
        ws = self.server.websocket()
        try:
            hello = ws.recv_json()
            self.assertEqual(hello["type"], "hello")
            self.assertEqual(hello["protocol"], 1)
            _, health = self.server.json("GET", "/api/health")
            self.assertEqual(hello["session"], health["session"])
            self.assertEqual(hello["rates"]["display"], 60)
            self.assertIn("trunk", hello["links"])
            frames = ws.messages(3.0, "state")
        finally:
            ws.close()
        rate = (len(frames) - 1) / (frames[-1][0] - frames[0][0])
        # 60 Hz, loosely: the machine may be busy with other tests, and ASan slows the server (the
        # rate itself, within 5 % at every speed, is api_frame_rate's, run unsanitized).
        self.assertGreater(rate, 40)
        self.assertLess(rate, 72)
        frame = frames[-1][1]
        for key in ("time", "step", "support_foot", "q", "qd", "torque", "links", "zmp", "com", "pen", "push", "power",
                    "joint_power", "walk", "tipping"):
            self.assertIn(key, frame)
        self.assertEqual(frame["walk"], "walking")
        self.assertEqual(set(frame["torque"]), set(hello["joints"]))
        self.assertEqual(set(frame["links"]), set(hello["links"]))
        self.assertEqual(len(frame["links"]["trunk"]["orientation"]), 4)
        self.assertEqual(set(frame["q"]), set(hello["joints"]))
        times = [f["time"] for _, f in frames]
        self.assertTrue(all(b > a for a, b in zip(times, times[1:])), "simulation time must advance frame by frame")

    def test_put_gait_is_taken_over_the_next_steps_through_gaits_on_the_way(self):
        _, gait = self.server.json("GET", "/api/gait")
        old_period = gait["gait"]["step_period"]
        new_period = 0.6 if abs(old_period - 0.6) > 0.05 else 0.9
        ws = self.server.websocket()
        try:
            ws.recv_json()
            before = ws.messages(2 * old_period + 0.2, "state")
            status, body = self.server.json("PUT", "/api/gait", {"step_period": new_period})
            self.assertEqual(status, 200, body)
            step_at_put = self.server.json("GET", "/api/sim")[1]["step"]
            after = []
            announced = []
            # Long enough for the steps of the plan and two of the new gait after the step walking now.
            end = time.monotonic() + (body["steps"] + 3) * max(old_period, new_period) + 0.5
            while time.monotonic() < end:
                message = ws.recv_json()
                if message["type"] == "state":
                    after.append((time.monotonic(), message))
                elif message["type"] == "gait":
                    announced.append(message)
        finally:
            ws.close()
        durations = step_durations(before + after)
        tick = 1 / 60
        steps = body["steps"]  # the gaits on the way, one a step, then the new one
        self.assertGreaterEqual(steps, 1)
        # The step walking when the change was accepted finishes with the old period ...
        self.assertAlmostEqual(durations[step_at_put], old_period, delta=2 * tick)
        # ... then (from the next boundary, or one later if the PUT met a boundary) each step is
        # shorter than the one before, down to the new period, which every later step keeps.
        changing = [k for k in sorted(durations) if k > step_at_put + 1]
        self.assertTrue(changing, durations)
        for a, b in zip(changing, changing[1:]):
            self.assertLessEqual(durations[b], durations[a] + 2 * tick, msg=str(durations))
        arrived = [k for k in changing if k > step_at_put + 1 + steps]
        self.assertTrue(arrived, "%s (%d steps)" % (durations, steps))
        for k in arrived:
            self.assertAlmostEqual(durations[k], new_period, delta=2 * tick, msg=str(durations))
        statuses = [m["status"] for m in announced]
        self.assertIn("pending", statuses)
        self.assertIn("walking", statuses)
        walking = next(m for m in announced if m["status"] == "walking" and m["steps_left"] == 0)
        self.assertAlmostEqual(walking["gait"]["step_period"], new_period)
        self.assertIn(walking["step"], (step_at_put + steps, step_at_put + steps + 1))

    def test_sweep_progress_and_errors_are_announced(self):
        ws = self.server.websocket()
        try:
            ws.recv_json()
            status, started = self.server.json("POST", "/api/sweeps",
                                               {"parameter": "step_length", "from": 0.1, "to": 0.3, "step": 0.01})
            self.assertEqual(status, 202)
            self.assertEqual(self.server.json("PUT", "/api/gait",
                                              {"zmp_schedule": [{"until": 1, "x": 0.076, "y": -0.0275}],
                                               "step_period": 0.5, "step_length": 0.34})[0], 422)
            sweeps, errors = [], []
            end = time.monotonic() + 30
            while time.monotonic() < end and not (sweeps and sweeps[-1]["state"] == "done" and errors):
                message = ws.recv_json()
                if message["type"] == "sweep" and message["id"] == started["id"]:
                    sweeps.append(message)
                elif message["type"] == "error":
                    errors.append(message)
        finally:
            ws.close()
        self.assertEqual(sweeps[-1]["state"], "done")
        self.assertEqual(sweeps[-1]["done"], sweeps[-1]["total"])
        self.assertEqual(errors[0]["code"], "infeasible")

    def test_preset_saves_and_deletes_are_announced(self):
        ws = self.server.websocket()
        try:
            ws.recv_json()
            self.assertEqual(self.server.json("PUT", "/api/presets/announced", {"step_period": 0.6})[0], 201)
            self.assertEqual(self.server.json("DELETE", "/api/presets/announced")[0], 204)
            self.assertEqual(self.server.json("PUT", "/api/presets/not%20a%20name", {})[0], 400)  # refused: no news
            announced = []
            end = time.monotonic() + 10
            while time.monotonic() < end and len(announced) < 2:
                message = ws.recv_json()
                if message["type"] == "presets":
                    announced.append(message)
        finally:
            ws.close()
        self.assertEqual([(m["change"], m["name"]) for m in announced],
                         [("saved", "announced"), ("deleted", "announced")])
        self.assertEqual(announced[0]["gait"]["step_period"], 0.6)  # the preset as saved
        self.assertNotIn("gait", announced[1])

    def test_a_client_that_never_reads_loses_frames_not_server_memory(self):
        stalled = self.server.websocket(receive_buffer=4096)  # reads nothing after the handshake
        reader = self.server.websocket()
        try:
            reader.recv_json()
            time.sleep(1.0)
            rss_start = self.server.rss_kib()
            _, stats_start = self.server.json("GET", "/api/stats")
            frames = reader.messages(8.0, "state")  # meanwhile the stalled client's queue overflows
            rss_end = self.server.rss_kib()
            _, stats_end = self.server.json("GET", "/api/stats")
        finally:
            reader.close()
            stalled.sock.close()
        dropped = stats_end["server"]["frames_dropped"] - stats_start["server"]["frames_dropped"]
        self.assertGreater(dropped, 100, "the stalled client's oldest frames must be dropped")
        self.assertLess(rss_end - rss_start, 4096, "the server grew by %d KiB" % (rss_end - rss_start))
        rate = (len(frames) - 1) / (frames[-1][0] - frames[0][0])
        self.assertGreater(rate, 48, "the reading client must keep its pace")

    def test_websocket_on_another_path_is_refused(self):
        ws = self.server.websocket(path="/api/gait")
        self.assertEqual(ws.status, 404)
        ws.sock.close()
        status, headers, _ = self.server.request("GET", "/ws")
        self.assertEqual(status, 426)


class StopClosesClients(unittest.TestCase):
    def test_sigterm_and_sigint_close_the_stream_and_exit_0(self):
        for sig in (signal.SIGTERM, signal.SIGINT):
            server = Server().start()
            ws = server.websocket()
            ws.recv_json()
            started = time.monotonic()
            server.process.send_signal(sig)
            opcode = None
            while opcode != 0x8:
                opcode, _ = ws.recv()
            self.assertEqual(ws.close_code, 1001)  # going away
            ws.sock.close()
            self.assertEqual(server.stop(sig), 0)
            self.assertLess(time.monotonic() - started, 5)
            self.assertIn("stopped", server.stderr())


if __name__ == "__main__":
    unittest.main(verbosity=2)
