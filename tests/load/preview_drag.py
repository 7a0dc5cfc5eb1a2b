#!/usr/bin/env python3
"""A drag's previews against the real server (docs/performance.md, "Previews while dragging"):
for `--seconds` an input event every `--every` ms, each a POST /api/solve?client=ID of the next
gait of the drag (the step period moving 0.5 ms per event), sent as it happens on a pool of
connections, as a page does, while a WebSocket client reads the live walk's frames. Prints the
latency from event to answer of the answered previews (p50, p95, max) and how many were
superseded by newer ones.
  tests/load/preview_drag.py [--seconds 2] [--every 16] [--bopbop PATH]
"""
import argparse
import concurrent.futures
import os
import sys
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "support"))
import bopbop_server  # noqa: E402


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--seconds", type=float, default=2.0)
    parser.add_argument("--every", type=float, default=16.0, help="ms between input events")
    parser.add_argument("--bopbop", default=os.path.join(bopbop_server.SOURCE, "build", "release", "server", "bopbop"))
    args = parser.parse_args()
    bopbop_server.BOPBOP = args.bopbop
    server = bopbop_server.Server().start()
    stop = threading.Event()
    ws = server.websocket()

    def watch():
        while not stop.is_set():
            ws.recv()

    watcher = threading.Thread(target=watch, daemon=True)
    watcher.start()
    answered, superseded, other = [], 0, []
    try:
        events = int(args.seconds * 1000 / args.every)
        start = time.monotonic()

        def preview(k):
            at = start + k * args.every / 1000
            time.sleep(max(0.0, at - time.monotonic()))
            gait = {"step_period": 0.75 + 0.0005 * k, "step_length": 0.204}
            status, _ = server.json("POST", "/api/solve?client=drag&rate=60", gait)
            return status, time.monotonic() - at

        with concurrent.futures.ThreadPoolExecutor(max_workers=16) as pool:
            for status, latency in pool.map(preview, range(events)):
                if status == 200:
                    answered.append(latency * 1000)
                elif status == 409:
                    superseded += 1
                else:
                    other.append(status)
    finally:
        stop.set()
        server.stop()
    answered.sort()
    pick = lambda q: answered[min(len(answered) - 1, int(q * len(answered)))]  # noqa: E731
    print("%d events every %g ms: %d previews answered, %d superseded, %d other (%s)"
          % (events, args.every, len(answered), superseded, len(other), sorted(set(other))))
    if answered:
        print("event to answer: p50 %.1f ms, p95 %.1f ms, max %.1f ms" % (pick(0.5), pick(0.95), answered[-1]))


if __name__ == "__main__":
    main()
