"""python3 -m bopbop sweep: `bopbop sweep` from Python, on a Dask cluster (bopbop.distributed):
the same flags and the same CSV or JSON, plus --scheduler (an address; "local", the default, is a
local cluster of this machine's cores) and --batch (gaits per task). Exit statuses as bopbop's:
0 done, 2 bad arguments (one line naming the flag or field and its range).

    python3 -m bopbop sweep --period 0.6:0.9:0.05 --length 0.15:0.25:0.05 --scheduler tcp://host:8786
"""
import argparse
import json
import sys

from . import _bopbop

AXIS_POINTS = 2000  # values along one axis, as bopbop sweep
GRID_POINTS = 1000000  # gaits of a grid, as bopbop sweep


class UsageError(Exception):
    """A bad argument: exit status 2 with its message."""


def parser():
    p = argparse.ArgumentParser(prog="python3 -m bopbop sweep",
                                description="Solve a grid of gaits on a Dask cluster: the product of ranges of step "
                                            "period, step length, ZMP points (the flags of bopbop sweep).")
    p.add_argument("command", choices=["sweep"])
    p.add_argument("--period", default="0.75", metavar="S or A:B:STEP", help="step period, seconds, or a range")
    p.add_argument("--length", default="0.204", metavar="M or A:B:STEP", help="step length, metres, or a range")
    p.add_argument("--zmp-x", metavar="I=A:B:STEP[,...]", help="x of ZMP segment I (from 0), metres, over a range")
    p.add_argument("--zmp-y", metavar="I=A:B:STEP[,...]", help="y of ZMP segment I (from 0), metres, over a range")
    p.add_argument("--zmp", metavar="FILE.json", help="ZMP schedule: a JSON array of {until, x, y} (phase, m, m)")
    p.add_argument("--rate", default="250", metavar="HZ", help="samples per second of each solution (10 to 5000)")
    p.add_argument("--format", default="json", help="json|csv")
    p.add_argument("--out", metavar="FILE", help="write there instead of standard output")
    p.add_argument("--models", metavar="DIR", help="models folder as the workers see it (default: the package's)")
    p.add_argument("--scheduler", default="local", metavar="ADDRESS",
                   help="tcp://host:8786, or local: a local cluster of this machine's cores")
    p.add_argument("--batch", type=int, metavar="N", help="gaits per task (rounded up to whole warm-start chains)")
    return p


def number(flag, text):
    value = _bopbop._parse_number(text)
    if value is None:
        raise UsageError("--%s must be a number, got '%s'" % (flag, text))
    return value


def axes_of(args):
    """The axes in bopbop sweep's order: step_period, step_length, the ZMP points' x, then their y."""
    axes = []
    for flag, parameter in (("period", "step_period"), ("length", "step_length")):
        text = getattr(args, flag)
        if ":" in text:
            axes += _bopbop._axis_from_text(parameter, text, AXIS_POINTS)
    for coordinate in "xy":
        text = getattr(args, "zmp_" + coordinate)
        if text is not None:
            axes += _bopbop._zmp_axes_from_text("--zmp-" + coordinate, coordinate, text, AXIS_POINTS)
    if not axes:
        raise UsageError("give at least one swept range: --period A:B:STEP, --length A:B:STEP, --zmp-x or --zmp-y "
                         "SEGMENT=A:B:STEP")
    return axes


def base_of(args, model):
    """The gait of the flags that are not ranges, checked against the body as bopbop sweep does."""
    fields = {}
    for flag, field in (("period", "step_period"), ("length", "step_length")):
        if ":" not in getattr(args, flag):
            fields[field] = number(flag, getattr(args, flag))
    if args.zmp is not None:
        try:
            with open(args.zmp) as f:
                fields["zmp_schedule"] = json.load(f)
        except OSError:
            raise UsageError("--zmp: cannot read " + args.zmp)
        except ValueError as e:
            raise UsageError("--zmp: %s is not JSON: %s" % (args.zmp, e))
    gait = _bopbop.Gait.from_dict(fields)
    gait.check(model)
    return gait


def grid_of(args, model):
    grid = _bopbop.Grid(axes_of(args), base_of(args, model))
    if len(grid) > GRID_POINTS:
        raise UsageError("the grid has %d gaits, at most %d are allowed" % (len(grid), GRID_POINTS))
    return grid


def run(args):
    if args.format not in ("json", "csv"):
        raise UsageError("--format must be json or csv, got '%s'" % args.format)
    rate = number("rate", args.rate)
    model = _bopbop.Model(args.models) if args.models else None
    grid = grid_of(args, model)
    from . import distributed  # Dask's import takes a second: only once the arguments are good
    scheduler = None if args.scheduler == "local" else args.scheduler
    result = distributed.sweep(grid, scheduler, batch=args.batch, rate=rate, model=args.models)
    text = result.to_json() + "\n" if args.format == "json" else result.to_csv()
    if args.out:
        try:
            with open(args.out, "w") as f:
                f.write(text)
        except OSError:
            raise UsageError("--out: cannot write " + args.out)
    else:
        sys.stdout.write(text)


def main(argv=None):
    args = parser().parse_args(argv)
    try:
        run(args)
    except (UsageError, _bopbop.GaitError, _bopbop.ModelError) as e:
        print("python3 -m bopbop sweep: %s" % e, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
