"""Previews while dragging (POST /api/solve?client=ID, docs/api.md): warm from the walked gait and
equal to a cold solve, only each client's newest request solved and answered (older ones 409
superseded), other clients untouched, the live walk untouched, the solve limits kept. Against the
real server (tests/support/bopbop_server.py), with raw sockets for the bursts so that a burst's
requests arrive within a fraction of a solve."""
import json
import os
import socket
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "support"))
from bopbop_server import ServerTestCase, read_to_end, status_of  # noqa: E402

# Summary numbers of a warm solve against a cold one: both converge to the solver's tolerance
# (residual 1e-10), so their results agree far closer than this.
SOLVER_AGREEMENT = 1e-6
BURST = 8  # requests of one client at once: the solve endpoint's limit (8 running or waiting)


def gait(k):
    """The k-th gait of a drag, far enough from the walked gait that each solve takes a while."""
    return {"step_period": 1.0 + 0.01 * k, "step_length": 0.3}


def raw_post(path, body, port):
    text = json.dumps(body)
    return ("POST %s HTTP/1.1\r\nHost: 127.0.0.1:%d\r\nContent-Type: application/json\r\nContent-Length: %d\r\n"
            "Connection: close\r\n\r\n%s" % (path, port, len(text), text)).encode()


def burst(port, requests):
    """Sends every (path, body) on its own connection, all opened first, then reads the answers:
    [(status, parsed body)] in the order sent."""
    sockets = [socket.create_connection(("127.0.0.1", port), timeout=60) for _ in requests]
    try:
        for sock, (path, body) in zip(sockets, requests):
            sock.sendall(raw_post(path, body, port))
        answers = []
        for sock in sockets:
            data = read_to_end(sock)
            answers.append((status_of(data), json.loads(data.split(b"\r\n\r\n", 1)[1] or b"null")))
        return answers
    finally:
        for sock in sockets:
            sock.close()


class Preview(ServerTestCase):

    def test_a_preview_is_the_cold_solve_of_its_gait(self):
        status, preview = self.server.json("POST", "/api/solve?client=page-1&rate=60", gait(0))
        self.assertEqual(status, 200, preview)
        status, cold = self.server.json("POST", "/api/solve?rate=60", gait(0))
        self.assertEqual(status, 200, cold)
        self.assertEqual(preview["gait"], cold["gait"])
        for key in ("mean_power", "peak_power", "energy_per_metre", "trunk_pitch_max"):
            self.assertAlmostEqual(preview["summary"][key], cold["summary"][key],
                                   delta=SOLVER_AGREEMENT * max(1.0, abs(cold["summary"][key])), msg=key)
        self.assertEqual(len(preview["samples"]["t"]), len(cold["samples"]["t"]))

    def test_only_the_newest_of_a_burst_is_solved_and_other_clients_are_untouched(self):
        live = self.server.json("GET", "/api/gait")[1]
        requests = [("/api/solve?client=dragging&rate=500", gait(k)) for k in range(BURST - 1)]
        requests.append(("/api/solve?client=other&rate=500", gait(BURST)))
        answers = burst(self.server.port, requests)
        statuses = [status for status, _ in answers]
        for (status, body), (_, asked) in zip(answers, requests):
            self.assertIn(status, (200, 409), body)
            if status == 409:
                self.assertEqual(body["error"]["code"], "superseded")
            else:
                self.assertEqual(body["gait"]["step_period"], asked["step_period"])
        solved = statuses[:-1].count(200)
        self.assertGreaterEqual(solved, 1, "a burst's newest request is answered")
        self.assertLess(solved, BURST - 1, "stale requests of a burst are not all solved: %s" % statuses)
        self.assertEqual(statuses[-1], 200, "another client's preview is not made stale")
        self.assertEqual(self.server.json("GET", "/api/gait")[1], live, "a preview leaves the walk alone")

    def test_a_flood_keeps_the_solve_limits(self):
        answers = burst(self.server.port, [("/api/solve?client=flood", gait(k % 10)) for k in range(40)])
        self.assertLessEqual({status for status, _ in answers}, {200, 409, 429})
        self.assertIn(200, [status for status, _ in answers], "the newest request the limits took is answered")
        self.assertEqual(self.server.json("GET", "/api/health")[0], 200)

    def test_a_bad_client_names_the_field(self):
        for client in ("", "a%20b", "x" * 65, "..%2Fx", "%C3%A9"):
            status, body = self.server.json("POST", "/api/solve?client=" + client, gait(0))
            self.assertEqual(status, 400, client)
            self.assertEqual(body["error"]["field"], "client", client)
            self.assertIn("1 to 64", body["error"]["message"])

    def test_an_infeasible_candidate_says_why(self):
        infeasible = {"step_period": 0.5, "step_length": 0.34, "zmp_schedule": [{"until": 1, "x": 0.076, "y": -0.0275}]}
        status, body = self.server.json("POST", "/api/solve?client=page-2", infeasible)
        self.assertEqual(status, 422, body)
        self.assertEqual(body["error"]["code"], "infeasible")
        self.assertTrue(body["error"]["message"])


if __name__ == "__main__":
    unittest.main()
