#!/usr/bin/env python3
"""An external controller for BopBop's live walk, over the /controller WebSocket (docs/api.md,
"External controllers"). Python 3 standard library only.

    python3 examples/controller.py [--url ws://127.0.0.1:8080/controller] [--rate 200]
                                   [--timing lock-step|real-time] [--seconds 10] [--token TOKEN]
                                   [--law assist|recovery]

It takes charge, then at each control instant reads the sensors (encoders, the support sole's
centre of pressure and normal force, the trunk's IMU) and answers with torques added to the
solved ones. Two laws:

- assist (the default): the built-in feedback left on, a light damping of the waist joints' rate
  errors (the encoders against the reference), and a support-ankle torque that draws the centre
  of pressure back towards the sole's middle when the pressure sensor shows it near the toe or
  the heel.
- recovery (1 kHz, the built-in feedback off): joint PD tracking of the reference, and on the
  waist roll, the trunk's balance, a PD on the encoder's angle and the IMU's rate whose torque is
  limited so that the centre of pressure the pressure sensor will read stays 1 mm inside the
  sole's side edges. It recovers from sideways pushes the
  built-in feedback cannot (docs/online.md, "A controller that recovers from pushes").

It prints what it saw, the IMU's largest trunk rate among it, when it lets go; it stops early,
saying so, if the robot falls. Start the server first (scripts/run, or bopbop serve).
"""
import argparse
import base64
import json
import math
import os
import socket
import struct
import sys
import time
import urllib.parse
import urllib.request

TRUNK_DAMPING = 0.3      # N m s/rad, on the waist joints' rate errors
COP_GAIN = 50.0          # N m/m, support ankle torque per metre of centre of pressure past the band
COP_BAND = 0.6           # the share of the half-length inside which the centre of pressure is left alone


class Connection:
    """The least WebSocket client a controller needs: text messages, masked; pings answered."""

    def __init__(self, url, token=None):
        parts = urllib.parse.urlsplit(url)
        self.sock = socket.create_connection((parts.hostname, parts.port or 80), timeout=10)
        self.sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)  # one small message each way
        key = base64.b64encode(os.urandom(16)).decode()
        auth = "Authorization: Bearer %s\r\n" % token if token else ""
        path = parts.path + ("?" + parts.query if parts.query else "")
        self.sock.sendall(("GET %s HTTP/1.1\r\nHost: %s\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n%s"
                           "Sec-WebSocket-Key: %s\r\nSec-WebSocket-Version: 13\r\n\r\n"
                           % (path, parts.netloc, auth, key)).encode())
        self.pending = b""
        while b"\r\n\r\n" not in self.pending:
            self.pending += self._chunk()
        head, self.pending = self.pending.split(b"\r\n\r\n", 1)
        if not head.startswith(b"HTTP/1.1 101"):
            raise ConnectionError("the server refused the upgrade: " + head.decode().splitlines()[0])

    def _chunk(self):
        data = self.sock.recv(65536)
        if not data:
            raise ConnectionError("the server closed the connection")
        return data

    def _take(self, n):
        while len(self.pending) < n:
            self.pending += self._chunk()
        out, self.pending = self.pending[:n], self.pending[n:]
        return out

    def _frame(self, opcode, payload):
        mask = os.urandom(4)
        n = len(payload)
        size = bytes([0x80 | n]) if n < 126 else bytes([0x80 | 126]) + struct.pack("!H", n)
        body = bytes(b ^ mask[i % 4] for i, b in enumerate(payload))
        self.sock.sendall(bytes([0x80 | opcode]) + size + mask + body)

    def send(self, message):
        self._frame(0x1, json.dumps(message).encode())

    def receive(self):
        """The next JSON message; a close from the server raises ConnectionError."""
        while True:
            b0, b1 = self._take(2)
            n = b1 & 0x7F
            if n == 126:
                n = struct.unpack("!H", self._take(2))[0]
            elif n == 127:
                n = struct.unpack("!Q", self._take(8))[0]
            payload, opcode = self._take(n), b0 & 0x0F
            if opcode == 0x9:
                self._frame(0xA, payload)
            elif opcode == 0x8:
                raise ConnectionError("the server closed the connection")
            elif opcode == 0x1:
                return json.loads(payload)

    def close(self):
        try:
            self._frame(0x8, struct.pack("!H", 1000))
        except OSError:
            pass
        self.sock.close()


def sole_of(url):
    """GET /api/model's sole ({"length", "width"}, m) of the server at the /controller `url`."""
    parts = urllib.parse.urlsplit(url)
    http = urllib.parse.urlunsplit(("https" if parts.scheme == "wss" else "http", parts.netloc, "/api/model", "", ""))
    with urllib.request.urlopen(http, timeout=10) as answer:
        return json.load(answer)["sole"]


class Assist:
    """The assist law: N m per joint name, added to the solved torques and the built-in feedback."""

    feedback, rate = True, None  # the built-in feedback stays on; any control rate

    def __init__(self, sole):
        self.half_length = 0.5 * sole["length"]  # m

    def __call__(self, readings):
        return assist(readings, self.half_length)


def assist(readings, half_length):
    out = {}
    for joint in ("waist_pitch", "waist_roll"):
        error = readings["qd"][joint] - readings["reference"]["qd"][joint]
        out[joint] = -TRUNK_DAMPING * error
    cop_x = readings["sole"]["cop"][0]
    past = abs(cop_x) - COP_BAND * half_length
    if past > 0:
        # A positive support-ankle torque moves the centre of pressure forward (3 N m: 35 mm on
        # the reference body), so the torque that draws it back has the other sign.
        ankle = readings["support_foot"] + "_ankle_pitch"
        out[ankle] = -COP_GAIN * past * (1 if cop_x > 0 else -1)
    return out


# The recovery law's gains. The legs only pitch and the support foot is held flat, so sideways the
# trunk's roll is the only balance: with the centre of pressure held at a side edge the trunk's
# roll error diverges as e'' = w^2 e, w = 3.5 rad/s (a 16 kg trunk, its mass centre 0.17 m over
# the waist). The built-in feedback holds the centre of pressure 4 mm inside the edge.
KP_SUPPORT, KD_SUPPORT = 800.0, 2.0  # N m/rad, N m s/rad: the support leg's joints (400 drifts: late landings)
KP_SWING = {"ankle": 5.0, "knee": 500.0, "hip": 500.0}  # N m/rad, the swing leg's
KD_SWING = {"ankle": 0.05, "knee": 5.0, "hip": 5.0}     # N m s/rad (more damping is unstable at 1 kHz)
KP_PITCH, KD_PITCH = 50.0, 2.0       # waist pitch
KP_ROLL = 100.0   # N m/rad, waist roll: above the trunk's gravity stiffness m g l, about 26 N m/rad
KD_ROLL = 29.0    # N m s/rad: KD / KP = 1 / w, so that at the edge the torque turns on the trunk's capture point
COP_PER_ROLL_TORQUE = 0.0099  # m per N m: the sideways centre of pressure moves at once with the waist-roll torque
COP_MARGIN = 0.001            # m inside the sole's side edges where the centre of pressure is held


class Recovery:
    """The recovery law: N m per joint name, added to the solved torques, the built-in feedback off."""

    feedback, rate = False, 1000.0  # its gains are for the motion rate's instants

    def __init__(self, sole):
        self.edge = 0.5 * sole["width"] - COP_MARGIN  # m, the sideways centre of pressure allowed
        self.roll = 0.0  # N m, the waist-roll torque answered last: the centre of pressure read includes it

    def __call__(self, r):
        reference = r["reference"]

        def pd(joint, kp, kd):
            return kp * (reference["q"][joint] - r["q"][joint]) + kd * (reference["qd"][joint] - r["qd"][joint])

        out = {}
        for side in ("right", "left"):
            for part in ("ankle", "knee", "hip"):
                joint = "%s_%s_pitch" % (side, part)
                support = side == r["support_foot"]
                out[joint] = pd(joint, KP_SUPPORT, KD_SUPPORT) if support else pd(joint, KP_SWING[part], KD_SWING[part])
        out["waist_pitch"] = pd("waist_pitch", KP_PITCH, KD_PITCH)
        # The trunk's roll PD, its rate the IMU's gyro (about the trunk's x axis: the pelvis does not
        # roll, so it is the waist roll's rate), its torque limited by the pressure sensor: unless the
        # centre of pressure it would give, cop_y + c (tau - tau_last), passes the edge, then the torque
        # that puts it on the edge.
        roll_rate = r["imu"]["rate"][0]
        wanted = KP_ROLL * (reference["q"]["waist_roll"] - r["q"]["waist_roll"]) + KD_ROLL * (
            reference["qd"]["waist_roll"] - roll_rate)
        cop_y = r["sole"]["cop"][1]
        predicted = cop_y + COP_PER_ROLL_TORQUE * (wanted - self.roll)
        if abs(predicted) > self.edge:
            wanted = self.roll + (math.copysign(self.edge, predicted) - cop_y) / COP_PER_ROLL_TORQUE
        out["waist_roll"] = self.roll = wanted
        return out


LAWS = {"assist": Assist, "recovery": Recovery}


def run(url, rate, timing, seconds, token=None, on_miss="hold", law=None):
    """Takes charge for `seconds` of simulated time with `law` (a law's instance: Assist(sole) if
    none) at `rate` (the law's own if it has one); returns what it saw."""
    law = law or Assist(sole_of(url))
    rate = law.rate or rate
    connection = Connection(url, token)
    connection.send({"type": "hello", "rate": rate, "timing": timing, "on_miss": on_miss, "feedback": law.feedback})
    welcome = connection.receive()
    if welcome.get("type") != "welcome":
        connection.close()
        raise RuntimeError("not taken: %s" % welcome.get("reason", welcome))
    seen = {"readings": 0, "first_time": None, "last_time": None, "largest_cop": 0.0, "largest_rate": 0.0,
            "steps": 0, "wall": 0.0, "fell": None}
    start = time.monotonic()
    while True:
        message = connection.receive()
        if message["type"] == "fell":
            seen["fell"] = message["reason"]
            break
        if message["type"] != "readings":
            connection.close()
            raise RuntimeError("refused: %s" % message.get("reason", message))
        if seen["first_time"] is None:
            seen["first_time"] = message["time"]
        seen["readings"] += 1
        seen["last_time"] = message["time"]
        seen["steps"] = message["step"]
        seen["largest_cop"] = max(seen["largest_cop"], abs(message["sole"]["cop"][0]))
        seen["largest_rate"] = max(seen["largest_rate"], max(abs(w) for w in message["imu"]["rate"]))
        connection.send({"type": "torques", "seq": message["seq"], "torque": law(message)})
        if message["time"] - seen["first_time"] >= seconds:
            break
    seen["wall"] = time.monotonic() - start
    connection.close()
    return seen


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--url", default="ws://127.0.0.1:8080/controller")
    parser.add_argument("--rate", type=float, default=200.0, help="control instants per simulated second (Hz)")
    parser.add_argument("--timing", choices=("lock-step", "real-time"), default="lock-step")
    parser.add_argument("--seconds", type=float, default=10.0, help="simulated seconds to stay in charge")
    parser.add_argument("--token", help="the server's access token, if it has one")
    parser.add_argument("--law", choices=sorted(LAWS), default="assist",
                        help="assist (the built-in feedback on) or recovery (1 kHz, the feedback off)")
    args = parser.parse_args()
    try:
        seen = run(args.url, args.rate, args.timing, args.seconds, args.token, law=LAWS[args.law](sole_of(args.url)))
    except (OSError, RuntimeError) as e:
        print("controller: %s" % e, file=sys.stderr)
        return 1
    print("%d readings over %.2f s simulated (%.2f s wall), %d steps, largest |cop x| %.1f mm, "
          "largest trunk rate %.2f rad/s"
          % (seen["readings"], seen["last_time"] - seen["first_time"], seen["wall"], seen["steps"],
             1000 * seen["largest_cop"], seen["largest_rate"]))
    if seen["fell"]:
        print("controller: the robot fell: %s" % seen["fell"], file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
