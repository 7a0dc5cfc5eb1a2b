#!/usr/bin/python3
"""Soak test of `bopbop serve` (docs/reliability.md). Starts the real server (its own --data,
--port 0) and, for --duration seconds, keeps on it at once:

- well-behaved REST clients (keep-alive): GETs of the API and of static files, preset PUT, GET
  and DELETE, each answer's status known in advance;
- a gait change every second (PUT /api/gait, alternating between two valid gaits);
- --clients well-behaved WebSocket clients (tests/load/ws_load.cpp) reading the stream and
  checking that every state frame's index is the previous one plus one;
- bad requests (malformed JSON, out-of-range and unknown fields, unknown paths, a wrong
  method or media type, oversized bodies and headers, garbage bytes, bad WebSocket messages),
  each with the status or close it must get;
- clients that go away mid-way (part of a WebSocket frame or of an HTTP answer read, half a
  request or half a handshake sent).

It samples the server's RSS every second. It fails (exit status 1, the reasons on stderr) on a
crash or an unclean stop, any 5xx (answered, or in the access log), any unexpected status or
failed connection of a well-behaved client, any state frame lost or out of order at a
well-behaved WebSocket client, or RSS growth after the warm-up (see rss_verdict).

  tests/load/soak.py [--duration 600] [--clients 100] [--json summary.json]

BOPBOP and WS_LOAD (environment) name the two programs, as ctest sets them for every server test
(tests/CMakeLists.txt). Python 3 standard library only."""
import argparse
import collections
import http.client
import json
import os
import random
import re
import socket
import statistics
import struct
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from bopbop_server import SOURCE, Server, WebSocket  # noqa: E402

GAITS = [{"step_period": 0.75, "step_length": 0.204}, {"step_period": 0.8, "step_length": 0.22}]
STATIC = ["/", "/index.html", "/main.js", "/style.css", "/favicon.svg", "/viewer.js"]
API_GETS = ["/api/gait", "/api/stats", "/api/presets", "/api/health", "/api/sim", "/api/model"]
PRESETS_PER_CLIENT = 10
KIB = 1024


class Record:
    """What happened, by kind, from every thread: counts, and errors with a few examples each."""

    def __init__(self):
        self.lock = threading.Lock()
        self.counts = collections.Counter()
        self.errors = collections.Counter()
        self.examples = collections.defaultdict(list)

    def count(self, kind):
        with self.lock:
            self.counts[kind] += 1

    def error(self, kind, detail):
        with self.lock:
            self.errors[kind] += 1
            if len(self.examples[kind]) < 5:
                self.examples[kind].append(detail)


class Paced(threading.Thread):
    """Calls `once()` `rate` times a second until stopped; what it raises is an error of its kind."""

    def __init__(self, name, rate, record, stop):
        super().__init__(name=name, daemon=True)
        self.rate, self.record, self.stop = rate, record, stop

    def run(self):
        next_time = time.monotonic()
        while not self.stop.is_set():
            try:
                self.once()
            except (OSError, http.client.HTTPException, ValueError) as e:
                self.record.error("%s: %s" % (self.name, type(e).__name__), repr(e))
            next_time = max(next_time + 1.0 / self.rate, time.monotonic() - 1.0)  # no burst after a stall
            self.stop.wait(max(0.0, next_time - time.monotonic()))


class RestClient(Paced):
    """One keep-alive connection; GETs and its own presets, every status known beforehand."""

    def __init__(self, server, index, rate, record, stop):
        super().__init__("rest%d" % index, rate, record, stop)
        self.server, self.rng = server, random.Random(index)
        self.connection = http.client.HTTPConnection("127.0.0.1", server.port, timeout=30)
        self.presets = {"soak%d-%d" % (index, k): None for k in range(PRESETS_PER_CLIENT)}

    def call(self, method, path, body=None):
        headers = {"Content-Type": "application/json"} if body is not None else {}
        self.connection.request(method, path, body=json.dumps(body) if body is not None else None, headers=headers)
        response = self.connection.getresponse()
        return response.status, response.read()

    def expect(self, method, path, status, body=None):
        got, data = self.call(method, path, body)
        self.record.count("rest %s" % method)
        if got != status:
            self.record.error("rest: unexpected status",
                              "%s %s: %d, expected %d: %r" % (method, path, got, status, data[:200]))
        return data

    def once(self):
        try:
            self.one_request()
        except (OSError, http.client.HTTPException):
            self.connection.close()  # the next request opens a new one
            raise

    def one_request(self):
        choice = self.rng.random()
        if choice < 0.5:
            self.expect("GET", self.rng.choice(API_GETS), 200)
        elif choice < 0.75:
            self.expect(self.rng.choice(["GET", "HEAD"]), self.rng.choice(STATIC), 200)
        else:
            self.preset()

    def preset(self):
        name = self.rng.choice(list(self.presets))
        path = "/api/presets/" + name
        gait = self.presets[name]
        if gait is not None and self.rng.random() < 0.5:
            got = json.loads(self.expect("GET", path, 200))
            if (got["name"], got["gait"]) != (name, gait):
                self.record.error("rest: preset changed", "%s: %r, expected %r" % (name, got, gait))
        elif gait is not None and self.rng.random() < 0.5:
            self.expect("DELETE", path, 204)
            self.presets[name] = None
        else:
            body = {"step_period": round(self.rng.uniform(0.5, 1.2), 3),  # the accepted ranges (api.md "PUT /api/gait")
                    "step_length": round(self.rng.uniform(0.05, 0.34), 3)}
            answer = json.loads(self.expect("PUT", path, 201 if gait is None else 200, body))
            self.presets[name] = answer.get("gait")


class GaitChanger(Paced):
    """PUT /api/gait once a second, alternating between two valid gaits: 200 each time."""

    def __init__(self, server, record, stop):
        super().__init__("gait", 1.0, record, stop)
        self.server, self.turn = server, 0

    def once(self):
        self.turn += 1
        status, _, data = self.server.request("PUT", "/api/gait", GAITS[self.turn % 2])
        self.record.count("gait change")
        if status != 200:
            self.record.error("gait change: unexpected status", "%d: %r" % (status, data[:200]))


def raw_exchange(port, data, read_timeout=5.0):
    """Sends bytes on a new connection; returns the status of the answer, or None if closed without one."""
    sock = socket.create_connection(("127.0.0.1", port), timeout=read_timeout)
    try:
        sock.sendall(data)
        answer = b""
        while b"\r\n" not in answer:
            chunk = sock.recv(4096)
            if not chunk:
                break
            answer += chunk
    except ConnectionResetError:
        return None
    finally:
        sock.close()
    match = re.match(rb"HTTP/1\.[01] (\d{3})", answer)
    return int(match.group(1)) if match else None


def request_bytes(method, path, body=b"", headers=()):
    head = ["%s %s HTTP/1.1" % (method, path), "Host: 127.0.0.1"] + list(headers)
    if body:
        head += ["Content-Type: application/json", "Content-Length: %d" % len(body)]
    return ("\r\n".join(head) + "\r\n\r\n").encode() + body


def bad_http_requests():
    """(kind, bytes to send, the statuses it may get: None is a close without an answer)."""
    def json_put(path, text):
        return request_bytes("PUT", path, text.encode())

    return [
        ("malformed json", json_put("/api/gait", '{"step_period": '), {400}),
        ("json not an object", json_put("/api/gait", "[1, 2]"), {400}),
        ("out of range: step_period", json_put("/api/gait", '{"step_period": 5}'), {400}),
        ("out of range: step_length", json_put("/api/presets/soakbad", '{"step_length": -1}'), {400}),
        ("out of range: zmp", json_put("/api/gait", '{"zmp_schedule": [{"until": 1, "x": 0.5}]}'), {400}),
        ("out of range: speed", json_put("/api/sim", '{"speed": 100}'), {400}),
        ("unknown field", json_put("/api/gait", '{"bogus": 1}'), {400}),
        ("bad preset name", json_put("/api/presets/bad%20name", "{}"), {400}),
        ("unknown path", request_bytes("GET", "/api/nothing"), {404}),
        ("unknown file", request_bytes("GET", "/no/such/file.js"), {404}),
        ("dot-dot path", request_bytes("GET", "/../../etc/passwd"), {400}),
        ("wrong method", request_bytes("DELETE", "/api/gait"), {405}),
        ("wrong media type", request_bytes("PUT", "/api/gait", b"step_period=1", ["Content-Type: text/plain",
                                                                                  "Content-Length: 13"]), {415}),
        ("oversized body", request_bytes("PUT", "/api/gait", headers=["Content-Type: application/json",
                                                                      "Content-Length: %d" % (65 * KIB)]), {413}),
        ("oversized header", request_bytes("GET", "/api/gait", headers=["X-Big: " + "x" * (9 * KIB)]), {431}),
        ("bad request line", b"GET /api/gait HTTX/1.1\r\n\r\n", {400}),
        ("ws without upgrade", request_bytes("GET", "/ws"), {426}),
        ("garbage bytes", bytes(random.Random(1).getrandbits(8) for _ in range(300)) + b"\r\n\r\n", {400, None}),
        ("tls hello", bytes.fromhex("16030100a5010000a10303") + os.urandom(160), {400, None}),
    ]


def bad_websocket(port, kind):
    """Opens /ws, sends a bad message; true when the server does what it must: a close for a
    protocol error or an oversized message, nothing (the stream goes on) for a message it discards."""
    ws = WebSocket("127.0.0.1", port, timeout=5)
    try:
        if kind == "ws text message":
            ws.send(0x1, b"hello")  # read and discarded
        elif kind == "ws binary garbage":
            ws.send(0x2, os.urandom(100))
        elif kind == "ws oversized message":
            ws.send(0x1, b"x" * (5 * KIB))  # over the 4 KiB limit
        elif kind == "ws unmasked frame":
            ws.sock.sendall(b"\x81\x05hello")  # a client must mask
        elif kind == "ws reserved opcode":
            ws.sock.sendall(b"\x83\x80" + os.urandom(4))
        should_close = kind in ("ws oversized message", "ws unmasked frame", "ws reserved opcode")
        return closes_within(ws, 5.0 if should_close else 0.5) == should_close
    finally:
        ws.sock.close()


def closes_within(ws, seconds):
    end = time.monotonic() + seconds
    try:
        while time.monotonic() < end:
            if ws.recv()[0] == 0x8:
                return True
    except (ConnectionError, OSError):
        return True
    return False


WS_BAD = ["ws text message", "ws binary garbage", "ws oversized message", "ws unmasked frame", "ws reserved opcode"]


class BadClient(Paced):
    """One bad request a turn, on a new connection, checked against what it must get."""

    def __init__(self, server, rate, record, stop):
        super().__init__("bad", rate, record, stop)
        self.port, self.rng = server.port, random.Random(2)
        self.http = bad_http_requests()

    def once(self):
        if self.rng.random() < 0.2:
            kind = self.rng.choice(WS_BAD)
            self.record.count("bad: " + kind)
            if not bad_websocket(self.port, kind):
                self.record.error("bad: unexpected answer", kind)
            return
        kind, data, allowed = self.rng.choice(self.http)
        self.record.count("bad: " + kind)
        status = raw_exchange(self.port, data)
        if status not in allowed:
            self.record.error("bad: unexpected answer",
                              "%s: %s, expected one of %s" % (kind, status, sorted(allowed, key=str)))


def reset_on_close(sock):
    """Half of the time the connection ends with a reset (SO_LINGER 0) instead of a FIN."""
    if random.random() < 0.5:
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_LINGER, struct.pack("ii", 1, 0))


class Quitter(Paced):
    """A client that goes away mid-way; the server must shrug it off (any 5xx or crash shows)."""

    KINDS = ["ws mid-frame", "ws no close frame", "ws half handshake", "http mid-answer", "http half request",
             "http half body"]

    def __init__(self, server, rate, record, stop):
        super().__init__("quit", rate, record, stop)
        self.port, self.rng = server.port, random.Random(3)

    def once(self):
        kind = self.rng.choice(self.KINDS)
        self.record.count("quit: " + kind)
        if kind.startswith("ws ") and kind != "ws half handshake":
            ws = WebSocket("127.0.0.1", self.port, timeout=5)
            ws.recv()  # the hello
            if kind == "ws mid-frame":
                ws.sock.recv(self.rng.randint(1, 600))  # the start of a state frame
            reset_on_close(ws.sock)
            ws.sock.close()
            return
        sock = socket.create_connection(("127.0.0.1", self.port), timeout=5)
        try:
            if kind == "ws half handshake":
                sock.sendall(b"GET /ws HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upg")
            elif kind == "http mid-answer":
                sock.sendall(request_bytes("GET", self.rng.choice(["/api/model", "/api/openapi.json", "/main.js"])))
                sock.recv(self.rng.randint(1, 2000))
            elif kind == "http half request":
                sock.sendall(b"GET /api/ga")
            else:
                sock.sendall(request_bytes("PUT", "/api/gait", b'{"step_period": 0.8}')[:-10])
            reset_on_close(sock)
        finally:
            sock.close()


def rss_verdict(samples, warmup, margin_kib, margin_fraction):
    """The RSS after warm-up must stay flat. `warm` is the median of the samples in the last 10 s
    of the warm-up, `end` the median of the last 10 % of the run (at least 5 samples): medians, so
    that one sample taken amid a burst of allocations moves neither. Passes when end <= warm +
    max(margin_kib, margin_fraction * warm)."""
    warm_samples = [kib for t, kib in samples if warmup - 10 <= t <= warmup]
    tail = max(5, len(samples) // 10)
    warm, end = statistics.median(warm_samples), statistics.median(kib for _, kib in samples[-tail:])
    allowed = max(margin_kib, margin_fraction * warm)
    return {"start": samples[0][1], "warm": warm, "end": end, "max": max(k for _, k in samples),
            "allowed_growth": allowed, "growth": end - warm, "ok": end - warm <= allowed}


# An access-log line: time, method, target (both "-" when no request could be read), status, time, bytes.
ACCESS_LINE = re.compile(r"\S+Z \S+ \S+ (\d{3}) [\d.]+ms \d+B$")


def access_log_5xx(log):
    matches = (ACCESS_LINE.match(line) for line in log.splitlines())
    return [m.group(0) for m in matches if m and m.group(1).startswith("5")]


def server_messages(log):
    """Lines of stderr that are the server's own messages, not access-log lines."""
    return [line for line in log.splitlines() if not ACCESS_LINE.match(line)]


def sample_rss(server, samples, start, stop, record):
    while not stop.wait(1.0):
        try:
            samples.append((time.monotonic() - start, server.rss_kib()))
        except (OSError, AttributeError):
            record.error("server crashed", "no /proc entry at %.0f s" % (time.monotonic() - start))
            return


def run(args):
    server = Server(web=os.path.join(SOURCE, "web")).start()
    record, stop, samples = Record(), threading.Event(), []
    start = time.monotonic()
    ws_load = subprocess.Popen([args.ws_load, "--url", "http://127.0.0.1:%d" % server.port, "--clients",
                                str(args.clients), "--seconds", str(max(1.0, args.duration - 2.0))],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    threads = [threading.Thread(target=sample_rss, args=(server, samples, start, stop, record), daemon=True),
               GaitChanger(server, record, stop), BadClient(server, args.bad_rate, record, stop),
               Quitter(server, args.quit_rate, record, stop)]
    threads += [RestClient(server, i, args.rest_rate / 2, record, stop) for i in range(2)]
    for t in threads:
        t.start()
    while time.monotonic() - start < args.duration + 30 and ws_load.poll() is None and server.process.poll() is None:
        time.sleep(0.5)
    stop.set()
    for t in threads:
        t.join(30)
    elapsed = time.monotonic() - start
    crashed = server.process.poll() is not None
    if crashed:
        record.error("server crashed", "exit status %s" % server.process.returncode)
        ws_load.kill()
    ws_out, ws_err = ws_load.communicate(timeout=60)
    stats = None if crashed else server.json("GET", "/api/stats")[1]
    sim = None if crashed else server.json("GET", "/api/sim")[1]
    status = server.stop(keep_files=False)
    if not crashed and status != 0:
        record.error("unclean stop", "SIGTERM: exit status %s" % status)
    log = server.stderr()
    return summarize(args, record, samples, elapsed, ws_load.returncode, ws_out, ws_err, stats, sim, log)


def summarize(args, record, samples, elapsed, ws_status, ws_out, ws_err, stats, sim, log):
    for line in access_log_5xx(log):
        record.error("5xx in the access log", line)
    websocket = json.loads(ws_out) if ws_status == 0 else None
    if websocket is None:
        record.error("websocket client failed", (ws_err or "").strip()[:300])
    elif websocket["sequence_errors"]:
        record.error("state frames lost", "%d frames lost at %d of %d clients (%d breaks in the index)" % (
            websocket["frames_lost"], websocket["clients_losing_frames"], args.clients, websocket["sequence_errors"]))
    rss = rss_verdict(samples, args.warmup, args.rss_margin_mib * KIB, args.rss_margin_percent / 100) \
        if samples and samples[-1][0] > args.warmup else None  # a run cut short failed already
    if rss and not rss["ok"]:
        record.error("rss growth", "%.0f KiB after warm-up, %.0f KiB allowed" % (rss["growth"], rss["allowed_growth"]))
    requests = sum(record.counts.values())
    return {"duration": elapsed, "clients": args.clients, "warmup": args.warmup,
            "requests": requests, "requests_per_s": requests / elapsed, "by_kind": dict(sorted(record.counts.items())),
            "websocket": websocket, "rss_kib": rss, "rss_samples": samples,
            "server": stats and stats["server"], "director_overruns": stats and stats["director"]["overruns"],
            "sim": sim, "server_messages": collections.Counter(re.sub(r"\d+", "N", m) for m in server_messages(log)),
            "errors": dict(record.errors), "error_examples": dict(record.examples), "ok": not record.errors}


def print_summary(s):
    print("soak: %.0f s, %d WebSocket clients, %d requests (%.0f/s)"
          % (s["duration"], s["clients"], s["requests"], s["requests_per_s"]))
    ws = s["websocket"]
    if ws:
        rates = ws["frames_per_client_per_s"]
        print("  frames/s per client  min %.2f, mean %.2f, max %.2f; %d lost at %d clients; server dropped %d"
              % (rates["min"], rates["mean"], rates["max"],
                 ws["frames_lost"], ws["clients_losing_frames"], ws["frames_dropped"]))
    rss = s["rss_kib"]
    if rss:
        print("  RSS (MiB)            start %.1f, after warm-up %.1f, end %.1f, max %.1f (growth %.2f, allowed %.2f)"
              % tuple(rss[k] / KIB for k in ("start", "warm", "end", "max", "growth", "allowed_growth")))
    if s["sim"]:
        print("  walk                 step %d, tipping %s; director overruns %s"
              % (s["sim"]["step"], s["sim"]["tipping"], s["director_overruns"]))
    for kind, n in s["by_kind"].items():
        print("  %-36s %d" % (kind, n))
    for message, n in s["server_messages"].items():
        print("  server said %dx: %s" % (n, message[:120]))
    for kind, n in s["errors"].items():
        print("  ERROR %s: %d, e.g. %s" % (kind, n, s["error_examples"][kind][0]), file=sys.stderr)
    print("soak: %s" % ("PASS" if s["ok"] else "FAIL"))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--duration", type=float, default=600, help="seconds (default 600)")
    parser.add_argument("--warmup", type=float,
                        help="seconds before RSS must stay flat (default a quarter of the duration)")
    parser.add_argument("--clients", type=int, default=100, help="well-behaved WebSocket clients (default 100)")
    parser.add_argument("--rest-rate", type=float, default=200,
                        help="well-behaved REST requests per second (default 200)")
    parser.add_argument("--bad-rate", type=float, default=10, help="bad requests per second (default 10)")
    parser.add_argument("--quit-rate", type=float, default=10,
                        help="clients going away mid-way per second (default 10)")
    parser.add_argument("--rss-margin-mib", type=float, default=2,
                        help="RSS growth allowed after warm-up, MiB (default 2)")
    parser.add_argument("--rss-margin-percent", type=float, default=10,
                        help="or this much of the RSS if more (default 10)")
    parser.add_argument("--json", help="write the summary there as JSON")
    parser.add_argument("--ws-load", default=os.environ.get("WS_LOAD", "ws_load"), help="the WebSocket load client")
    args = parser.parse_args()
    if args.warmup is None:
        args.warmup = args.duration / 4
    if not 10 <= args.warmup <= args.duration * 0.8:
        parser.error("--warmup must be between 10 s and 80 %% of --duration, got %g" % args.warmup)
    summary = run(args)
    print_summary(summary)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(summary, f, indent=2)
    return 0 if summary["ok"] else 1


if __name__ == "__main__":
    sys.exit(main())
