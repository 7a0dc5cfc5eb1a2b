"""The stream's frame rate at every speed, against the real server over /ws: the display rate is
a wall-clock rate (docs/online.md, "Pacing"; issue 13). A pacing test: left out of the sanitized
run (scripts/test-sanitized), where ASan's slowdown is what it would measure."""
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "support"))
from bopbop_server import ServerTestCase  # noqa: E402

WAIT = 30  # s, for the WebSocket's messages


class FramesOnTheWallClock(ServerTestCase):
    """The display rate is a wall-clock rate (issue 13): at every speed the stream sends frames at
    it, and each frame moves the simulated time on by speed / display rate."""

    DISPLAY = 60  # Hz, serve's default display rate
    WINDOW = 3.0  # s of wall time watched at each speed
    RATE_TOLERANCE = 0.05  # of the display rate
    MOTION_CYCLE = 0.001  # s: a frame shows the first motion cycle at or past its time

    def test_frame_rate_and_time_per_frame_at_each_speed(self):
        for speed in (0.1, 0.25, 1, 4):
            with self.subTest(speed=speed):
                self.assertEqual(self.server.json("PUT", "/api/sim", {"speed": speed})[0], 200)
                ws = self.server.websocket(timeout=WAIT)
                try:
                    frames = [m for _, m in ws.messages(self.WINDOW, "state") if abs(m["speed"] - speed) < 1e-9]
                finally:
                    ws.close()
                first, last = frames[0], frames[-1]
                shown = last["index"] - first["index"]  # frames the loop made meanwhile, sent or not
                self.assertGreater(shown, 0)
                self.assertLessEqual(len(frames) - 1, shown)
                rate = len(frames) / self.WINDOW
                self.assertAlmostEqual(rate / self.DISPLAY, 1, delta=self.RATE_TOLERANCE,
                                       msg="%.1f frames a second at speed %g" % (rate, speed))
                per_frame = (last["time"] - first["time"]) / shown
                self.assertAlmostEqual(per_frame, speed / self.DISPLAY, delta=self.MOTION_CYCLE / shown * 2,
                                       msg="simulated s per frame at speed %g" % speed)


if __name__ == "__main__":
    unittest.main()
