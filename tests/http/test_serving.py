"""Serving and running: static files from web/ only (MIME types, no listing, no way out),
the access log, presets kept across a restart, and the command line of `bopbop serve`
(api.md, its opening and "Everything else: the front end"). The limits are test_limits.py's."""
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from bopbop_server import BOPBOP, Server, ServerTestCase, raw_request, status_of  # noqa: E402


class StaticFiles(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = Server()
        secret = os.path.join(cls.server.dir, "secret.txt")
        with open(secret, "w") as f:
            f.write("outside web/")
        cls.server.start()
        os.symlink(secret, os.path.join(cls.server.web, "escape.txt"))

    @classmethod
    def tearDownClass(cls):
        cls.server.stop()

    def test_files_with_their_mime_types(self):
        for path, mime in (("/", "text/html"), ("/index.html", "text/html"), ("/style.css", "text/css"),
                           ("/app.js", "text/javascript"), ("/sub/data.json", "application/json"),
                           ("/sub/", "text/html")):
            status, headers, _ = self.server.request("GET", path)
            self.assertEqual(status, 200, path)
            self.assertTrue(headers["content-type"].startswith(mime), (path, headers["content-type"]))
            self.assertEqual(headers["x-content-type-options"], "nosniff")

    def test_head_gives_the_length_without_the_body(self):
        _, _, body = self.server.request("GET", "/index.html")
        status, headers, data = self.server.request("HEAD", "/index.html")
        self.assertEqual((status, data), (200, b""))
        self.assertEqual(int(headers["content-length"]), len(body))

    def test_no_directory_listing(self):
        os.makedirs(os.path.join(self.server.web, "empty"), exist_ok=True)
        self.assertEqual(self.server.request("GET", "/empty/")[0], 404)
        self.assertEqual(self.server.request("GET", "/empty")[0], 404)

    def test_no_path_outside_web(self):
        for path in ("/../secret.txt", "/sub/../../secret.txt", "/%2e%2e/secret.txt", "/%2E%2E%2Fsecret.txt",
                     "/sub/%2e%2e%2f%2e%2e%2fsecret.txt", "/..%2fsecret.txt", "/%252e%252e/secret.txt",
                     "/escape.txt", "/.hidden", "/sub/%00.html", "/%zz", "//etc/passwd", "/../../../../etc/passwd"):
            answer = raw_request(self.server.port, "GET %s HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n" % path)
            self.assertIn(status_of(answer), (400, 404), path)
            self.assertNotIn(b"outside web/", answer, path)
            self.assertNotIn(b"root:", answer, path)


class AccessLog(ServerTestCase):
    def test_one_access_log_line_per_request(self):
        self.server.request("GET", "/api/health?probe=log")
        self.server.request("GET", "/api/nothing-here")
        time.sleep(0.1)
        lines = self.server.stderr().splitlines()
        health = [line for line in lines if "GET /api/health?probe=log 200 " in line]
        self.assertEqual(len(health), 1, lines[-5:])
        self.assertRegex(health[0],
                         r"^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z GET /api/health\?probe=log 200 [0-9.]+ms \d+B$")
        self.assertTrue(any("GET /api/nothing-here 404 " in line for line in lines))


class Presets(unittest.TestCase):
    def test_presets_survive_a_restart_and_leave_no_temporary_files(self):
        first = Server().start()
        try:
            self.assertEqual(first.json("PUT", "/api/presets/brisk", {"step_period": 0.6, "step_length": 0.25})[0], 201)
            self.assertEqual(first.json("PUT", "/api/presets/calm", {"step_period": 1.0})[0], 201)
            self.assertEqual(first.request("DELETE", "/api/presets/calm")[0], 204)
        finally:
            self.assertEqual(first.stop(keep_files=True), 0)
        try:
            self.assertEqual(sorted(os.listdir(first.data)), ["brisk.json"])
            second = Server(web=first.web, data=first.data).start()
            try:
                status, body = second.json("GET", "/api/presets/brisk")
                self.assertEqual(status, 200)
                self.assertEqual((body["gait"]["step_period"], body["gait"]["step_length"]), (0.6, 0.25))
                self.assertEqual([p["name"] for p in second.json("GET", "/api/presets")[1]["presets"]], ["brisk"])
            finally:
                second.stop()
        finally:
            shutil.rmtree(first.dir, ignore_errors=True)


class CommandLine(unittest.TestCase):
    def run_bopbop(self, *args):
        data = tempfile.mkdtemp(prefix="bopbop-test-data-")  # never the user's own presets folder
        try:
            return subprocess.run([BOPBOP, "serve", "--data", data, *args], capture_output=True, text=True, timeout=30)
        finally:
            shutil.rmtree(data, ignore_errors=True)

    def test_help_lists_every_flag_with_its_default(self):
        result = self.run_bopbop("--help")
        self.assertEqual(result.returncode, 0)
        for flag in ("--host ADDRESS", "--port PORT", "--web DIR", "--models DIR", "--data DIR", "--max-connections N",
                     "--threads N"):
            self.assertIn(flag, result.stdout)
        self.assertIn("(default: 127.0.0.1)", result.stdout)
        self.assertIn("(default: 8080)", result.stdout)

    def test_bad_arguments_exit_2_with_one_line(self):
        for args in (["--port", "70000"], ["--host", "localhost.example"], ["--web", "/nonexistent/web"], ["--bogus"],
                     ["--threads", "0"]):
            result = self.run_bopbop(*args)
            self.assertEqual(result.returncode, 2, (args, result.stderr))
            self.assertEqual(len(result.stderr.strip().splitlines()), 1, result.stderr)

    def test_a_port_in_use_exits_2(self):
        with socket.socket() as taken:
            taken.bind(("127.0.0.1", 0))
            taken.listen()
            result = self.run_bopbop("--port", str(taken.getsockname()[1]))
        self.assertEqual(result.returncode, 2, result.stderr)
        self.assertIn("cannot listen", result.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)
