#!/usr/bin/env python3
"""Set the live gait, sweep one of its parameters on the server, follow the sweep's progress
and print a table of the results. Python 3 standard library only.

    python3 examples/sweep.py [--url http://127.0.0.1:8080] [--period 0.75]
                              [--sweep step_length] [--from 0.15] [--to 0.25] [--step 0.01]

Start the server first (scripts/run, or bopbop serve). The sweep runs over the live gait just
set: its other fields stay what --period and the server's gait make them.
"""
import argparse
import json
import math
import sys
import time
import urllib.error
import urllib.request

# Straight to the server, whatever proxy the environment names: it is on this machine.
OPENER = urllib.request.build_opener(urllib.request.ProxyHandler({}))


def call(url, method, path, body=None):
    """The parsed JSON answer; on an error status, the server's message and exit 1."""
    data = json.dumps(body).encode() if body is not None else None
    request = urllib.request.Request(url + path, data=data, method=method,
                                     headers={"Content-Type": "application/json"} if data else {})
    try:
        with OPENER.open(request, timeout=60) as response:
            return json.load(response)
    except urllib.error.HTTPError as e:
        error = json.load(e).get("error", {})
        sys.exit("%s %s: %d %s: %s" % (method, path, e.code, error.get("code"), error.get("message")))
    except urllib.error.URLError as e:
        sys.exit("cannot reach %s (is bopbop serve running?): %s" % (url, e.reason))


def wait_for(url, job_id):
    """Polls the job, drawing its progress on stderr, until it is no longer running."""
    while True:
        job = call(url, "GET", "/api/sweeps/" + job_id)
        print("\r  %d/%d gaits" % (job["done"], job["total"]), end="", file=sys.stderr, flush=True)
        if job["state"] != "running":
            print(file=sys.stderr)
            return job
        time.sleep(0.2)


def print_table(parameter, results):
    unit = "s" if parameter == "step_period" else "m"
    print("%12s  %9s  %13s  %15s  %14s  %12s" % (parameter + " " + unit, "converged", "mean power W",
                                                 "energy J/m", "trunk roll deg", "pen side mm"))
    for r in results:
        value = r["gait"][parameter]
        if "summary" in r:
            s = r["summary"]
            print("%12.3f  %9s  %13.2f  %15.2f  %14.2f  %12.1f" % (
                value, "yes" if s["converged"] else "no", s["mean_power"], s["energy_per_metre"],
                math.degrees(s["trunk_roll_max"]), 1000 * s["pen_lateral_excursion"]))
        else:
            print("%12.3f  %9s  %s" % (value, "no", r["error"]["message"]))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--url", default="http://127.0.0.1:8080", help="the server (default: %(default)s)")
    parser.add_argument("--period", type=float, default=0.75,
                        help="step period of the live gait, s (default: %(default)s)")
    parser.add_argument("--sweep", choices=("step_length", "step_period"), default="step_length",
                        help="the parameter swept (default: %(default)s)")
    parser.add_argument("--from", dest="start", type=float, default=0.15,
                        help="first value, m or s (default: %(default)s)")
    parser.add_argument("--to", type=float, default=0.25, help="last value, inclusive (default: %(default)s)")
    parser.add_argument("--step", type=float, default=0.01, help="spacing (default: %(default)s)")
    args = parser.parse_args()
    url = args.url.rstrip("/")

    live = call(url, "PUT", "/api/gait", {"step_period": args.period})
    print("live gait: step period %.3f s, step length %.3f m, mean power %.2f W" % (
        live["gait"]["step_period"], live["gait"]["step_length"], live["summary"]["mean_power"]), file=sys.stderr)
    job = call(url, "POST", "/api/sweeps",
               {"parameter": args.sweep, "from": args.start, "to": args.to, "step": args.step})
    print("sweep %s: %d gaits" % (job["id"], job["total"]), file=sys.stderr)
    done = wait_for(url, job["id"])
    if done["state"] != "done":
        sys.exit("sweep %s was %s" % (job["id"], done["state"]))
    print_table(args.sweep, done["results"])


if __name__ == "__main__":
    main()
