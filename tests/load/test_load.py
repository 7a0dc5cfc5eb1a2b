"""The WebSocket load client (tests/load/ws_load.cpp) against the real server, small: it
connects, reads frames at the display rate and reports what the benchmark reports. The
numbers themselves are benchmarks (docs/performance.md), not pass/fail criteria."""
import json
import os
import subprocess
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from bopbop_server import Server  # noqa: E402


class LoadClient(unittest.TestCase):
    def test_twenty_clients_for_two_seconds(self):
        server = Server().start()
        try:
            result = subprocess.run([os.environ["WS_LOAD"], "--url", "http://127.0.0.1:%d" % server.port,
                                     "--clients", "20", "--seconds", "2"], capture_output=True, text=True, timeout=60)
        finally:
            server.stop()
        self.assertEqual(result.returncode, 0, result.stderr)
        report = json.loads(result.stdout)
        self.assertEqual(report["clients"], 20)
        self.assertGreater(report["frames_per_client_per_s"]["min"], 40)
        for key in ("p50", "p99", "max"):
            self.assertIn(key, report["frame_interval_ms"])
        self.assertGreaterEqual(report["server_cpu_cores"], 0)


if __name__ == "__main__":
    unittest.main(verbosity=2)
