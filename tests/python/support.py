"""What the Python package's tests share: the bopbop executable they compare with (BOPBOP, set
by CTest), and results without the one number two runs never share, the wall time of a solve."""
import json
import os
import subprocess

BOPBOP = os.environ.get("BOPBOP", "bopbop")
SOURCE = os.environ.get("BOPBOP_SOURCE", os.path.join(os.path.dirname(__file__), "..", ".."))


def cli(*args, check=True):
    """Runs `bopbop ARGS...`; (exit status, standard output, standard error)."""
    done = subprocess.run([BOPBOP, *args], capture_output=True, text=True)
    if check and done.returncode != 0:
        raise AssertionError("bopbop %s: exit %d\n%s" % (" ".join(args), done.returncode, done.stderr))
    return done.returncode, done.stdout, done.stderr


def cli_json(*args):
    return json.loads(cli(*args)[1])


def untimed(value):
    """`value` (JSON-like) with every "solve_time" removed: the rest must agree to the last digit."""
    if isinstance(value, dict):
        return {k: untimed(v) for k, v in value.items() if k != "solve_time"}
    if isinstance(value, list):
        return [untimed(v) for v in value]
    return value


def without_column(csv_text, column):
    """The CSV's rows with one column left out."""
    rows = [line.split(",") for line in csv_text.splitlines()]
    at = rows[0].index(column)
    return [row[:at] + row[at + 1:] for row in rows]
