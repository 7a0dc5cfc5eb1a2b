"""Presets are never lost or half-written (docs/reliability.md): writer threads PUT and DELETE
presets as fast as the server answers, the server is killed with SIGKILL at a random moment,
restarted on the same --data, and every acknowledged write must be there, whole, five times
over. Then files planted by hand: a truncated temporary file and a garbage preset."""
import json
import os
import random
import shutil
import signal
import sys
import tempfile
import threading
import time
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from bopbop_server import Server  # noqa: E402

WRITERS = 4
NAMES_PER_WRITER = 6
ROUNDS = 5


def random_gait(rng):
    """Complete gait parameters inside the ranges of docs/api.md (a preset is not solved)."""
    cuts = sorted(rng.sample(range(1, 100), rng.randint(0, 3)))
    untils = [c / 100 for c in cuts] + [1.0]
    return {"step_period": rng.uniform(0.5, 1.2), "step_length": rng.uniform(0.05, 0.34),
            "zmp_schedule": [{"until": u, "x": rng.uniform(-0.07, 0.07), "y": rng.uniform(-0.025, 0.025)}
                             for u in untils]}


REFERENCE_BODY = {"parameters": {"height": 1.0, "mass": 30.0}}  # what a preset keeps of the body served


class Writer(threading.Thread):
    """PUTs (and now and then DELETEs) its own names until the server dies. `state` is what the
    server has acknowledged per name (a gait, or None when deleted or never written); `in_flight`
    is the write sent but not answered when the connection broke: it may or may not have landed."""

    def __init__(self, server, index, state, failures):
        super().__init__(daemon=True)
        self.server, self.rng = server, random.Random(index * 7919 + time.monotonic_ns())
        self.names = ["w%d-%d" % (index, k) for k in range(NAMES_PER_WRITER)]
        self.state, self.failures = state, failures
        self.in_flight = None
        self.acknowledged = 0

    def run(self):
        while True:
            name = self.rng.choice(self.names)
            gait = None if self.rng.random() < 0.2 else random_gait(self.rng)
            self.in_flight = (name, gait)
            try:
                status, body = self.write(name, gait)
            except OSError:
                return  # the server was killed: in_flight stays as it was
            self.check(name, gait, status, body)
            self.in_flight = None
            self.state[name] = gait
            self.acknowledged += 1

    def write(self, name, gait):
        if gait is None:
            return self.server.json("DELETE", "/api/presets/" + name)
        return self.server.json("PUT", "/api/presets/" + name, gait)

    def check(self, name, gait, status, body):
        existed = self.state.get(name) is not None
        if gait is None:
            expected = 204 if existed else 404
        else:
            expected = 200 if existed else 201
            if body != {"name": name, "gait": gait, "same_body": True}:
                self.failures.append("PUT %s answered %r for %r" % (name, body, gait))
        if status != expected:
            method = "DELETE" if gait is None else "PUT"
            self.failures.append("%s %s: %d, expected %d" % (method, name, status, expected))


class PresetDurability(unittest.TestCase):
    def setUp(self):
        self.data = tempfile.mkdtemp(prefix="bopbop-presets-")
        self.addCleanup(shutil.rmtree, self.data, ignore_errors=True)

    def start(self):
        server = Server(data=self.data).start()
        self.addCleanup(lambda: server.process.poll() is None and server.stop(signal.SIGKILL))
        return server

    def test_every_acknowledged_write_survives_sigkill(self):
        state = {}  # name -> the gait the server last acknowledged, None when absent
        acknowledged = 0
        for round_ in range(ROUNDS):
            server = self.start()
            self.check_store(server, state, "round %d start" % round_)
            failures = []
            writers = [Writer(server, i, state, failures) for i in range(WRITERS)]
            for w in writers:
                w.start()
            time.sleep(random.uniform(0.5, 2.0))
            self.assertEqual(server.stop(signal.SIGKILL), -signal.SIGKILL)
            for w in writers:
                w.join(30)
                self.assertFalse(w.is_alive(), "a writer hung after the kill")
            self.assertEqual(failures, [], "round %d" % round_)
            acknowledged += sum(w.acknowledged for w in writers)
            # A write in flight at the kill landed or did not: either is whole, nothing else is.
            self.resolve_in_flight(state, [w.in_flight for w in writers if w.in_flight])
        self.check_store(self.start(), state, "after the last kill")
        self.assertGreater(acknowledged, ROUNDS * WRITERS, "too few writes to mean anything")

    def resolve_in_flight(self, state, in_flight):
        """Starts a server only to see which of the unanswered writes landed; updates `state`."""
        server = self.start()
        for name, gait in in_flight:
            status, body = server.json("GET", "/api/presets/" + name)
            found = body["gait"] if status == 200 else None
            self.assertIn(found, (state.get(name), gait), "%s is neither the old nor the new preset" % name)
            state[name] = found
        server.stop()

    def check_store(self, server, state, when):
        """The server lists exactly the presets acknowledged, each as written, and the folder holds
        nothing else: no temporary file of a killed write is left or served."""
        present = {name: gait for name, gait in state.items() if gait is not None}
        status, listing = server.json("GET", "/api/presets")
        self.assertEqual(status, 200, when)
        self.assertEqual({p["name"]: p["gait"] for p in listing["presets"]}, present, when)
        for name, gait in state.items():
            status, body = server.json("GET", "/api/presets/" + name)
            self.assertEqual((status, body["gait"] if status == 200 else None), (200 if gait else 404, gait),
                             "%s, %s" % (when, name))
        self.assertEqual(sorted(os.listdir(self.data)), sorted(name + ".json" for name in present), when)
        for name, gait in present.items():
            with open(os.path.join(self.data, name + ".json")) as f:
                self.assertEqual(json.load(f), dict(gait, body=REFERENCE_BODY),
                                 "%s: the file of %s" % (when, name))
        self.assertNotIn("ignoring preset", server.stderr(), when)

    def test_files_planted_by_hand(self):
        """A truncated temporary file (a write killed before its rename) is removed at start; a
        garbage or truncated preset file is skipped by the listing and 404 to GET (one line on
        stderr), and a PUT replaces it; a valid file written by hand is a preset."""
        good = {"step_period": 0.7, "step_length": 0.2, "zmp_schedule": [{"until": 1.0, "x": 0.0, "y": 0.0}]}
        files = {".brisk.json.tmp4242.0": '{"step_period": 0.6, "step_le',
                 "truncated.json": '{"step_period": 0.6, "step_le',
                 "garbage.json": "\x00\xff not json",
                 "hand.json": json.dumps(good),
                 "notes.txt": "not a preset"}
        for name, text in files.items():
            with open(os.path.join(self.data, name), "w") as f:
                f.write(text)
        server = self.start()
        self.assertEqual(server.json("GET", "/api/health")[0], 200)
        self.assertFalse(os.path.exists(os.path.join(self.data, ".brisk.json.tmp4242.0")))
        self.assertEqual(server.json("GET", "/api/presets"),
                         (200, {"presets": [{"name": "hand", "gait": good, "same_body": True}]}))
        for name in ("truncated", "garbage", "brisk"):
            self.assertEqual(server.json("GET", "/api/presets/" + name)[0], 404, name)
        for name in ("truncated", "garbage"):
            self.assertIn("ignoring preset \"%s/%s.json\"" % (self.data, name), server.stderr())
        self.assertEqual(server.json("PUT", "/api/presets/garbage", good),
                         (200, {"name": "garbage", "gait": good, "same_body": True}))
        self.assertEqual(server.json("GET", "/api/presets/garbage"),
                         (200, {"name": "garbage", "gait": good, "same_body": True, "body": REFERENCE_BODY}))
        self.assertEqual([p["name"] for p in server.json("GET", "/api/presets")[1]["presets"]], ["garbage", "hand"])
        self.assertTrue(os.path.exists(os.path.join(self.data, "notes.txt")), "a file not of the store is left alone")
        server.stop()


if __name__ == "__main__":
    unittest.main(verbosity=2)
