"""The limits that hold under abuse (api.md "Limits"): each test crosses one, checks the
documented answer, and checks that the server still serves a well-behaved client meanwhile."""
import http.client
import json
import os
import socket
import sys
import time
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from bopbop_server import Server, ServerTestCase, read_to_end, raw_request, status_of  # noqa: E402

IDLE = 2  # --idle-timeout of the servers here, in seconds


def still_served(test, server):
    """A well-behaved client is answered at once."""
    started = time.monotonic()
    test.assertEqual(server.request("GET", "/api/health", timeout=5)[0], 200)
    return time.monotonic() - started


def closed_after(sock, limit):
    """Seconds until the server closes `sock` (reads and drops what it sends), or None past `limit`."""
    sock.settimeout(0.2)
    started = time.monotonic()
    while time.monotonic() - started < limit:
        try:
            if not sock.recv(65536):
                return time.monotonic() - started
        except socket.timeout:
            continue
        except ConnectionResetError:
            return time.monotonic() - started
    return None


class Sizes(ServerTestCase):
    server_options = {"extra": ["--max-connections", "3"]}

    def test_header_over_8_kib_is_431(self):
        answer = raw_request(self.server.port,
                             "GET /api/health HTTP/1.1\r\nHost: x\r\nX-Big: %s\r\n\r\n" % ("a" * 9000))
        self.assertEqual(status_of(answer), 431)
        self.assertIn(b"header_too_large", answer)
        still_served(self, self.server)

    def test_chunked_body_over_64_kib_is_413(self):
        chunk = b"x" * 4096
        body = b"".join(b"%x\r\n%s\r\n" % (len(chunk), chunk) for _ in range(17)) + b"0\r\n\r\n"
        answer = raw_request(self.server.port,
                             b"PUT /api/gait HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                             b"Transfer-Encoding: chunked\r\n\r\n" + body)
        self.assertEqual(status_of(answer), 413)
        still_served(self, self.server)

    def test_not_http_is_400(self):
        self.assertEqual(status_of(raw_request(self.server.port, "HELLO\r\n\r\n")), 400)

    def test_connections_past_the_cap_get_503(self):
        time.sleep(0.2)  # the other tests' connections are gone
        held = [socket.create_connection(("127.0.0.1", self.server.port)) for _ in range(3)]
        try:
            time.sleep(0.2)
            answer = raw_request(self.server.port, "GET /api/health HTTP/1.1\r\nHost: x\r\n\r\n")
            self.assertEqual(status_of(answer), 503)
            self.assertIn(b"too_many_connections", answer)
            self.assertIn(b"Retry-After: 1", answer)
        finally:
            for sock in held:
                sock.close()
        time.sleep(0.2)
        still_served(self, self.server)


class SlowClients(ServerTestCase):
    """Idle and slow clients are cut at --idle-timeout: a slowloris cannot hold connections."""

    server_options = {"extra": ["--idle-timeout", str(IDLE)]}

    def test_a_silent_connection_is_closed(self):
        with socket.create_connection(("127.0.0.1", self.server.port)) as sock:
            waited = closed_after(sock, 4 * IDLE)
        self.assertIsNotNone(waited, "a silent connection was kept past %d s" % (4 * IDLE))
        self.assertGreater(waited, 0.8 * IDLE)

    def test_a_header_trickled_a_byte_at_a_time_is_cut(self):
        """Each byte comes well within the timeout; the header as a whole does not."""
        slow = [socket.create_connection(("127.0.0.1", self.server.port)) for _ in range(20)]
        cut = [None] * len(slow)
        started = time.monotonic()
        try:
            for sock in slow:
                sock.sendall(b"GET /api/health HTTP/1.1\r\n")
            for tick in range(int(4 * IDLE / 0.25)):
                time.sleep(0.25)
                for i, sock in enumerate(slow):
                    if cut[i] is not None:
                        continue
                    try:
                        sock.sendall(b"X")
                    except OSError:
                        cut[i] = time.monotonic() - started
                if tick % 4 == 0:
                    self.assertLess(still_served(self, self.server), 1.0)
                if all(c is not None for c in cut):
                    break
        finally:
            for sock in slow:
                sock.close()
        self.assertTrue(all(c is not None for c in cut), "slow clients still open after %d s: %s" % (4 * IDLE, cut))
        self.assertLess(max(cut), 3 * IDLE)

    def test_a_body_trickled_a_byte_at_a_time_is_cut(self):
        with socket.create_connection(("127.0.0.1", self.server.port)) as sock:
            sock.sendall(b"PUT /api/gait HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                         b"Content-Length: 1000\r\n\r\n")
            started, gone = time.monotonic(), None
            while time.monotonic() - started < 4 * IDLE:
                time.sleep(0.25)
                try:
                    sock.sendall(b" ")
                except OSError:
                    gone = time.monotonic() - started
                    break
        self.assertIsNotNone(gone, "a trickled body kept its connection past %d s" % (4 * IDLE))
        still_served(self, self.server)

    def test_a_kept_alive_connection_is_closed_once_idle(self):
        with socket.create_connection(("127.0.0.1", self.server.port)) as sock:
            sock.sendall(b"GET /api/health HTTP/1.1\r\nHost: x\r\n\r\n")
            sock.settimeout(5)
            self.assertIn(b" 200 ", sock.recv(65536))
            self.assertIsNotNone(closed_after(sock, 4 * IDLE))


class Work(ServerTestCase):
    """Solves and sweeps are bounded: past the bound a 429 with Retry-After, and nothing queued."""

    def test_solves_past_the_bound_get_429_with_retry_after(self):
        """40 solves sent at once on 40 connections: 8 run or wait, the others are refused at once."""
        body = json.dumps({"step_period": 0.8}).encode()
        request = (b"POST /api/solve?rate=5000 HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                   b"Connection: close\r\nContent-Length: %d\r\n\r\n%s" % (len(body), body))
        socks = [socket.create_connection(("127.0.0.1", self.server.port), timeout=60) for _ in range(40)]
        for sock in socks:
            sock.sendall(request)
        self.assertLess(still_served(self, self.server), 1.0)
        answers = []
        for sock in socks:
            answers.append(read_to_end(sock))
            sock.close()
        statuses = [status_of(a) for a in answers]
        refused = [a for a in answers if status_of(a) == 429]
        self.assertEqual(set(statuses), {200, 429}, statuses)
        self.assertGreaterEqual(statuses.count(200), 8)
        for answer in refused:
            self.assertIn(b"Retry-After: 1\r\n", answer)
            self.assertIn(b'"too_many_solves"', answer)
        # Nothing was left queued: the server answers a solve again.
        self.assertEqual(self.server.json("POST", "/api/solve", {})[0], 200)
        self.assertEqual(self.server.json("GET", "/api/stats")[1]["server"]["solves_waiting"], 0)

    def test_sweeps_past_the_bound_get_429_with_retry_after(self):
        big = {"parameter": "step_period", "from": 0.5, "to": 1.2, "step": 0.0036}  # 195 points
        ids = [self.server.json("POST", "/api/sweeps", big)[1]["id"] for _ in range(2)]
        status, headers, data = self.server.request("POST", "/api/sweeps", big)
        self.assertEqual(status, 429)
        self.assertEqual(json.loads(data)["error"]["code"], "too_many_sweeps")
        self.assertGreaterEqual(int(headers["retry-after"]), 1)
        still_served(self, self.server)
        for job_id in ids:
            self.server.request("DELETE", "/api/sweeps/" + job_id)

    def test_a_sweep_past_the_point_cap_is_400_naming_step(self):
        status, body = self.server.json("POST", "/api/sweeps",
                                        {"parameter": "step_length", "from": 0.05, "to": 0.34, "step": 0.001})
        self.assertEqual(status, 400)
        self.assertEqual(body["error"]["field"], "step")
        self.assertIn("200", body["error"]["message"])


class WebSocketMessages(ServerTestCase):
    def test_a_message_over_4_kib_closes_that_client_only(self):
        watcher, abuser = self.server.websocket(), self.server.websocket()
        try:
            for ws in (watcher, abuser):
                self.assertEqual(ws.recv_json()["type"], "hello")
            abuser.send(0x1, b"x" * 3000)  # under the limit: read and dropped
            abuser.send(0x1, b"x" * 5000)
            while True:
                opcode, _ = abuser.recv()
                if opcode == 0x8:
                    break
            self.assertEqual(abuser.close_code, 1009)  # message too big (RFC 6455 7.4.1)
            states = watcher.messages(0.5, "state")
            self.assertGreater(len(states), 10)
        finally:
            watcher.close()
            abuser.sock.close()


class Presets(unittest.TestCase):
    def test_the_thousand_and_first_preset_is_429_and_a_delete_makes_room(self):
        server = Server().start()
        try:
            conn = persistent(server.port)
            for i in range(1000):
                status = put_preset(conn, "p%04d" % i)
                self.assertEqual(status, 201, i)
            status = put_preset(conn, "one-too-many")
            self.assertEqual(status, 429)
            self.assertEqual(put_preset(conn, "p0001"), 200)  # replacing one is not a new one
            self.assertEqual(server.request("DELETE", "/api/presets/p0000")[0], 204)
            self.assertEqual(put_preset(conn, "one-too-many"), 201)
            self.assertEqual(len(os.listdir(server.data)), 1000)
            still_served(self, server)
            conn.close()
        finally:
            server.stop()


def persistent(port):
    return http.client.HTTPConnection("127.0.0.1", port, timeout=30)


def put_preset(conn, name):
    conn.request("PUT", "/api/presets/" + name, body=json.dumps({"step_period": 0.8}),
                 headers={"Content-Type": "application/json"})
    response = conn.getresponse()
    response.read()
    return response.status


if __name__ == "__main__":
    unittest.main(verbosity=2)
