#!/usr/bin/env python3
"""External controllers over loopback (docs/performance.md): lock-step round trips with
examples/controller.py's client, and real-time deadline misses at 200 Hz and 1 kHz control rates.
A measurement, not a test: it prints the numbers.

    BOPBOP=build/release/server/bopbop python3 tests/load/controller_bench.py [--seconds 5]

Lock-step: each readings-to-answer-to-next-readings cycle inside a display tick is one round trip
(the Director then sleeps to the tick's wall-clock deadline, so a walk at speed 4 and 1 kHz control
asks for at most 4,000 a second); the rate they could sustain is one over their median.
"""
import argparse
import json
import os
import statistics
import sys
import time
import urllib.request

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "examples"))
sys.path.insert(0, os.path.join(HERE, "..", "support"))
import controller  # noqa: E402
from bopbop_server import Server  # noqa: E402


def call(port, method, path, body=None):
    request = urllib.request.Request("http://127.0.0.1:%d%s" % (port, path), method=method,
                                     data=json.dumps(body).encode() if body is not None else None,
                                     headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(request, timeout=10) as answer:
        return json.load(answer)


def lock_step(port, seconds):
    """Round-trip times (s) at 1 kHz, speed 4, for `seconds` of wall time."""
    call(port, "PUT", "/api/sim", {"speed": 4})
    link = controller.Connection("ws://127.0.0.1:%d/controller" % port)
    link.send({"type": "hello", "rate": 1000, "timing": "lock-step"})
    link.receive()
    trips, end = [], time.monotonic() + seconds
    readings = link.receive()
    while time.monotonic() < end:
        sent = time.monotonic()
        link.send({"type": "torques", "seq": readings["seq"], "torque": {}})
        readings = link.receive()
        trips.append(time.monotonic() - sent)
    link.close()
    call(port, "PUT", "/api/sim", {"speed": 1})
    return trips


def real_time(port, rate, seconds):
    """The example's law in real time for `seconds` of simulated time; the status it leaves."""
    seen = controller.run("ws://127.0.0.1:%d/controller" % port, rate, "real-time", seconds)
    time.sleep(0.2)
    return seen, call(port, "GET", "/api/sim")["controller"]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--seconds", type=float, default=5.0)
    args = parser.parse_args()
    server = Server().start()
    try:
        trips = sorted(t for t in lock_step(server.port, args.seconds) if t < 0.005)  # within a tick
        median, p99 = statistics.median(trips), trips[int(0.99 * len(trips))]
        print("lock-step 1000 Hz: %d round trips within ticks, median %.0f us (%.0f a second), p99 %.0f us"
              % (len(trips), 1e6 * median, 1 / median, 1e6 * p99))
        for rate in (200, 1000):
            seen, status = real_time(server.port, rate, args.seconds)
            print("real-time %4d Hz: %d readings in %.2f s wall; %d answers applied, %d deadlines missed (%.2f %%)"
                  % (rate, seen["readings"], seen["wall"], status["answers"], status["misses"],
                     100.0 * status["misses"] / max(1, status["answers"] + status["misses"])))
    finally:
        server.stop()


if __name__ == "__main__":
    main()
