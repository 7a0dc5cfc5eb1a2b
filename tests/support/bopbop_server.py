"""Test helpers: start the real `bopbop serve` on a free loopback port, talk HTTP to it
(http.client: never through a proxy) and WebSocket (a minimal RFC 6455 client), stop it.
Python 3 standard library only."""
import unittest
import base64
import hashlib
import http.client
import json
import os
import re
import shutil
import signal
import socket
import struct
import subprocess
import tempfile
import time

BOPBOP = os.environ.get("BOPBOP", "bopbop")
SOURCE = os.environ.get("BOPBOP_SOURCE", os.path.join(os.path.dirname(__file__), "..", ".."))
WS_GUID = "258EAFA5-E914-47DA-95CA-C5AB0DC85B11"


class Server:
    """One `bopbop serve --port 0` process; the port is read from the URL it prints."""

    def __init__(self, web=None, data=None, extra=()):
        self.dir = tempfile.mkdtemp(prefix="bopbop-test-")
        self.web = web or make_web(os.path.join(self.dir, "web"))
        self.data = data or os.path.join(self.dir, "data")
        self.log_path = os.path.join(self.dir, "stderr.log")
        self.extra = list(extra)
        self.process = None
        self.final_stderr = None

    def start(self):
        command = [BOPBOP, "serve", "--port", "0", "--web", self.web, "--data", self.data] + self.extra
        self.log = open(self.log_path, "ab")
        self.process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=self.log)
        line = self.process.stdout.readline().decode()
        match = re.search(r"http://127\.0\.0\.1:(\d+)/", line)
        if not match:
            self.process.kill()
            raise RuntimeError("bopbop serve did not print its URL: %r\n%s" % (line, self.stderr()))
        self.port = int(match.group(1))
        return self

    def stop(self, sig=signal.SIGTERM, timeout=10, keep_files=False):
        """Signals the server and returns its exit status; its temporary folder goes unless kept."""
        if self.process.poll() is None:
            self.process.send_signal(sig)
        try:
            status = self.process.wait(timeout)
        except subprocess.TimeoutExpired:
            self.process.kill()
            raise
        self.process.stdout.close()
        self.log.close()
        self.final_stderr = self.stderr()
        if not keep_files:
            shutil.rmtree(self.dir, ignore_errors=True)
        return status

    def stderr(self):
        """What the server wrote on stderr (the access log): so far, or all of it once stopped."""
        if self.final_stderr is not None:
            return self.final_stderr
        with open(self.log_path, "rb") as f:
            return f.read().decode(errors="replace")

    def rss_kib(self):
        with open("/proc/%d/status" % self.process.pid) as f:
            return int(re.search(r"VmRSS:\s+(\d+) kB", f.read()).group(1))

    def request(self, method, path, body=None, headers=None, timeout=30):
        """(status, headers as a dict with lower-case names, body bytes)."""
        connection = http.client.HTTPConnection("127.0.0.1", self.port, timeout=timeout)
        headers = dict(headers or {})
        if isinstance(body, (dict, list)):
            body = json.dumps(body)
            headers.setdefault("Content-Type", "application/json")
        try:
            connection.request(method, path, body=body, headers=headers)
            response = connection.getresponse()
            data = response.read()
            return response.status, {k.lower(): v for k, v in response.getheaders()}, data
        finally:
            connection.close()

    def json(self, method, path, body=None, headers=None):
        """(status, parsed JSON body)."""
        status, _, data = self.request(method, path, body, headers)
        return status, json.loads(data) if data else None

    def websocket(self, **options):
        return WebSocket("127.0.0.1", self.port, **options)


def raw_request(port, text, timeout=5):
    """Sends bytes as they are (no client-side normalisation of the path) and returns the answer."""
    with socket.create_connection(("127.0.0.1", port), timeout=timeout) as sock:
        sock.sendall(text.encode() if isinstance(text, str) else text)
        return read_to_end(sock)


def read_to_end(sock):
    """Everything the server sends until it closes the connection."""
    data = b""
    while True:
        chunk = sock.recv(1 << 20)
        if not chunk:
            return data
        data += chunk


def status_of(answer):
    return int(answer.split(b" ", 2)[1])


class ServerTestCase(unittest.TestCase):
    """A test case with one real server, started for the whole class with `server_options`
    (Server's keyword arguments: web, data, extra flags)."""

    server_options = {}

    @classmethod
    def setUpClass(cls):
        cls.server = Server(**cls.server_options).start()

    @classmethod
    def tearDownClass(cls):
        cls.server.stop()


def make_web(folder):
    """A small front end to serve: an index, a stylesheet, a module, a sub-folder."""
    os.makedirs(os.path.join(folder, "sub"), exist_ok=True)
    files = {"index.html": "<!doctype html><title>test</title>", "style.css": "body{}",
             "app.js": "export const x = 1;", "sub/index.html": "<p>sub</p>", "sub/data.json": "{}",
             ".hidden": "secret"}
    for name, text in files.items():
        with open(os.path.join(folder, name), "w") as f:
            f.write(text)
    return folder


class WebSocket:
    """A WebSocket client of /ws: reads frames, answers pings, masks what it sends."""

    def __init__(self, host, port, path="/ws", receive_buffer=None, timeout=10, origin=None):
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        if receive_buffer:
            self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, receive_buffer)
        self.sock.settimeout(timeout)
        self.sock.connect((host, port))
        key = base64.b64encode(os.urandom(16)).decode()
        origin_line = "Origin: %s\r\n" % origin if origin else ""
        self.sock.sendall(("GET %s HTTP/1.1\r\nHost: %s:%d\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n%s"
                           "Sec-WebSocket-Key: %s\r\nSec-WebSocket-Version: 13\r\n\r\n"
                           % (path, host, port, origin_line, key)).encode())
        self.buffer = b""
        head = self._read_until(b"\r\n\r\n").decode()
        self.status = int(head.split()[1])
        if self.status == 101:
            expected = base64.b64encode(hashlib.sha1((key + WS_GUID).encode()).digest()).decode()
            if ("sec-websocket-accept: " + expected).lower() not in head.lower():
                raise RuntimeError("bad handshake answer:\n" + head)
        self.close_code = None

    def _read_until(self, marker):
        while marker not in self.buffer:
            chunk = self.sock.recv(65536)
            if not chunk:
                raise ConnectionError("closed during the handshake")
            self.buffer += chunk
        head, self.buffer = self.buffer.split(marker, 1)
        return head

    def _read_exact(self, n):
        while len(self.buffer) < n:
            chunk = self.sock.recv(65536)
            if not chunk:
                raise ConnectionError("connection closed")
            self.buffer += chunk
        data, self.buffer = self.buffer[:n], self.buffer[n:]
        return data

    def send(self, opcode, payload=b""):
        mask = os.urandom(4)
        header = bytes([0x80 | opcode])
        n = len(payload)
        if n < 126:
            header += bytes([0x80 | n])
        elif n < 65536:
            header += bytes([0x80 | 126]) + struct.pack("!H", n)
        else:
            header += bytes([0x80 | 127]) + struct.pack("!Q", n)
        masked = bytes(b ^ mask[i % 4] for i, b in enumerate(payload))
        self.sock.sendall(header + mask + masked)

    def recv(self):
        """(opcode, payload) of the next data or close frame; pings are answered on the way."""
        while True:
            b0, b1 = self._read_exact(2)
            opcode, n = b0 & 0x0F, b1 & 0x7F
            if n == 126:
                n = struct.unpack("!H", self._read_exact(2))[0]
            elif n == 127:
                n = struct.unpack("!Q", self._read_exact(8))[0]
            payload = self._read_exact(n)
            if opcode == 0x9:
                self.send(0xA, payload)
                continue
            if opcode == 0xA:
                continue
            if opcode == 0x8:
                self.close_code = struct.unpack("!H", payload[:2])[0] if len(payload) >= 2 else None
            return opcode, payload

    def recv_json(self):
        opcode, payload = self.recv()
        if opcode != 0x1:
            raise ConnectionError("expected a text message, got opcode %d (close code %s)" % (opcode, self.close_code))
        return json.loads(payload)

    def messages(self, seconds, type_=None):
        """Every message received during `seconds` (of one type if given), with arrival times."""
        end, out = time.monotonic() + seconds, []
        while time.monotonic() < end:
            message = self.recv_json()
            if type_ is None or message.get("type") == type_:
                out.append((time.monotonic(), message))
        return out

    def close(self):
        try:
            self.send(0x8, struct.pack("!H", 1000))
        except OSError:
            pass
        self.sock.close()
