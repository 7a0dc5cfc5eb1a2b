"""Safe defaults (api.md "Access"): the optional access token, the WebSocket's origin
check, CORS only for the allow-list, and the security headers of every answer."""
import base64
import hashlib
import json
import os
import re
import socket
import subprocess
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from bopbop_server import BOPBOP, SOURCE, Server, ServerTestCase  # noqa: E402

TOKEN = "correct-horse-battery"
ELSEWHERE = "https://lab.example:8443"


def bearer(token):
    return {"Authorization": "Bearer " + token}


class Token(ServerTestCase):
    server_options = {"extra": ["--token", TOKEN]}

    def assertUnauthorized(self, method, path, body=None, headers=None):
        status, answer_headers, data = self.server.request(method, path, body, headers)
        self.assertEqual(status, 401, (method, path, data))
        self.assertEqual(json.loads(data)["error"]["code"], "unauthorized")
        self.assertIn(method, json.loads(data)["error"]["message"])
        self.assertEqual(answer_headers["www-authenticate"], 'Bearer realm="bopbop"')

    def test_every_change_needs_the_token_and_changes_nothing_without_it(self):
        gait = self.server.json("GET", "/api/gait")[1]
        sim = self.server.json("GET", "/api/sim")[1]
        for method, path, body in [("PUT", "/api/gait", {"step_period": 0.9}), ("PUT", "/api/sim", {"paused": True}),
                                   ("POST", "/api/sim/reset", None),
                                   ("POST", "/api/sim/push", {"force": [5, 0, 0], "duration": 0.1}),
                                   ("POST", "/api/solve", {}), ("PUT", "/api/presets/kept", {}),
                                   ("DELETE", "/api/presets/kept", None),
                                   ("POST", "/api/sweeps",
                                    {"parameter": "step_period", "from": 0.6, "to": 0.7, "step": 0.05})]:
            self.assertUnauthorized(method, path, body)
            self.assertUnauthorized(method, path, body, bearer("wrong-token-of-same-size"[: len(TOKEN)]))
            basic = "Basic " + base64.b64encode(TOKEN.encode()).decode()
            self.assertUnauthorized(method, path, body, {"Authorization": basic})
        self.assertEqual(self.server.json("GET", "/api/gait")[1]["gait"], gait["gait"])
        self.assertFalse(self.server.json("GET", "/api/sim")[1]["paused"], sim)
        self.assertEqual(self.server.json("GET", "/api/presets")[1]["presets"], [])
        self.assertEqual(self.server.json("GET", "/api/sweeps")[1]["sweeps"], [])

    def test_with_the_token_changes_are_taken(self):
        self.assertEqual(self.server.json("PUT", "/api/presets/kept", {"step_period": 0.8}, bearer(TOKEN))[0], 201)
        lower_case = {"authorization": "bearer " + TOKEN}
        self.assertEqual(self.server.json("DELETE", "/api/presets/kept", None, lower_case)[0], 204)
        self.assertEqual(self.server.json("POST", "/api/solve", {}, bearer(TOKEN))[0], 200)

    def test_reading_and_watching_stay_open(self):
        for path in ["/api/health", "/api/model", "/api/gait", "/api/sim", "/api/stats", "/api/presets",
                     "/api/openapi.json", "/"]:
            self.assertEqual(self.server.request("GET", path)[0], 200, path)
        ws = self.server.websocket()
        try:
            self.assertEqual(ws.recv_json()["type"], "hello")
        finally:
            ws.close()


class TokenFromTheEnvironment(unittest.TestCase):
    def test_bopbop_token_is_read_when_no_flag_is_given(self):
        os.environ["BOPBOP_TOKEN"] = TOKEN
        try:
            server = Server().start()
        finally:
            del os.environ["BOPBOP_TOKEN"]
        try:
            self.assertEqual(server.request("PUT", "/api/sim", {"speed": 1.0})[0], 401)
            self.assertEqual(server.request("PUT", "/api/sim", {"speed": 1.0}, bearer(TOKEN))[0], 200)
        finally:
            server.stop()

    def test_a_token_too_short_or_with_spaces_is_refused_at_start(self):
        for token in ["short", "has a space in it"]:
            result = subprocess.run([BOPBOP, "serve", "--port", "0", "--token", token],
                                    capture_output=True, text=True, timeout=30)
            self.assertEqual(result.returncode, 2)
            self.assertIn("--token", result.stderr)
            self.assertIn("8 to 256", result.stderr)


def upgrade(server, origin=None, host=None):
    """The status of a WebSocket upgrade with this Origin (and Host)."""
    with socket.create_connection(("127.0.0.1", server.port), timeout=5) as sock:
        key = base64.b64encode(os.urandom(16)).decode()
        lines = ["GET /ws HTTP/1.1", "Host: %s" % (host or "127.0.0.1:%d" % server.port), "Upgrade: websocket",
                 "Connection: Upgrade", "Sec-WebSocket-Key: " + key, "Sec-WebSocket-Version: 13"]
        if origin:
            lines.append("Origin: " + origin)
        sock.sendall(("\r\n".join(lines) + "\r\n\r\n").encode())
        return int(sock.recv(4096).split(b" ", 2)[1])


class SameOriginByDefault(ServerTestCase):
    def test_the_websocket_takes_its_own_page_and_non_browsers_only(self):
        own = "http://127.0.0.1:%d" % self.server.port
        self.assertEqual(upgrade(self.server, own), 101)
        # Behind a TLS proxy:
        self.assertEqual(upgrade(self.server, "https://bopbop.lab:443", host="bopbop.lab:443"), 101)
        self.assertEqual(upgrade(self.server), 101)  # no Origin: not a browser
        self.assertEqual(upgrade(self.server, ELSEWHERE), 403)
        self.assertEqual(upgrade(self.server, "http://127.0.0.1:%d" % (self.server.port + 1)), 403)
        self.assertEqual(upgrade(self.server, "null"), 403)

    def test_no_cors_headers_for_anyone(self):
        for method in ["GET", "OPTIONS"]:
            _, headers, _ = self.server.request(method, "/api/gait", headers={"Origin": ELSEWHERE})
            self.assertNotIn("access-control-allow-origin", headers)


class AllowList(ServerTestCase):
    server_options = {"extra": ["--allow-origins", ELSEWHERE + ", http://other.example"]}

    def test_listed_origins_may_watch_and_get_cors(self):
        self.assertEqual(upgrade(self.server, ELSEWHERE), 101)
        self.assertEqual(upgrade(self.server, "http://other.example"), 101)
        self.assertEqual(upgrade(self.server, "https://unlisted.example"), 403)
        status, headers, _ = self.server.request("GET", "/api/gait", headers={"Origin": ELSEWHERE})
        self.assertEqual((status, headers["access-control-allow-origin"], headers["vary"]), (200, ELSEWHERE, "Origin"))
        status, headers, _ = self.server.request("GET", "/api/gait", headers={"Origin": "https://unlisted.example"})
        self.assertNotIn("access-control-allow-origin", headers)

    def test_the_preflight_allows_the_token_header(self):
        status, headers, _ = self.server.request("OPTIONS", "/api/gait", headers={
            "Origin": ELSEWHERE, "Access-Control-Request-Method": "PUT",
            "Access-Control-Request-Headers": "authorization"})
        self.assertEqual(status, 204)
        self.assertEqual(headers["access-control-allow-origin"], ELSEWHERE)
        self.assertIn("PUT", headers["access-control-allow-methods"])
        self.assertIn("Authorization", headers["access-control-allow-headers"])

    def test_a_malformed_list_is_refused_at_start(self):
        result = subprocess.run([BOPBOP, "serve", "--port", "0", "--allow-origins", "lab.example/path"],
                                capture_output=True, text=True, timeout=30)
        self.assertEqual(result.returncode, 2)
        self.assertIn("--allow-origins", result.stderr)


class SecurityHeaders(ServerTestCase):
    server_options = {"web": os.path.join(SOURCE, "web")}

    def test_the_page_gets_its_own_policy_as_a_header_and_may_not_be_framed(self):
        status, headers, html = self.server.request("GET", "/")
        self.assertEqual(status, 200)
        meta = re.search(rb'http-equiv="Content-Security-Policy" content="([^"]+)"', html).group(1).decode()
        self.assertEqual(headers["content-security-policy"], meta + "; frame-ancestors 'none'")
        # The import map, the page's one inline script, is allowed by its hash and nothing else is.
        import_map = re.search(rb'<script type="importmap">(.*?)</script>', html, re.S).group(1)
        digest = base64.b64encode(hashlib.sha256(import_map).digest()).decode()
        self.assertIn("script-src 'self' 'sha256-%s';" % digest, headers["content-security-policy"])
        self.assertNotIn("unsafe-inline", headers["content-security-policy"])

    def test_every_answer_has_nosniff_no_referrer_and_no_version(self):
        version = self.server.json("GET", "/api/health")[1]["version"]
        for method, path in [("GET", "/"), ("GET", "/api/gait"), ("GET", "/nothing"), ("PUT", "/api/gait"),
                             ("DELETE", "/api/health"), ("GET", "/%zz")]:
            status, headers, data = self.server.request(method, path)
            self.assertEqual(headers["x-content-type-options"], "nosniff", path)
            self.assertEqual(headers["referrer-policy"], "no-referrer", path)
            self.assertEqual(headers["server"], "bopbop", path)
            if status >= 400:
                self.assertNotIn(version.encode(), data, path)
                self.assertEqual(headers["content-security-policy"], "default-src 'none'; frame-ancestors 'none'")


if __name__ == "__main__":
    unittest.main(verbosity=2)
