#!/usr/bin/env python3
"""What the Python package costs on top of the engine, and what distributing a sweep costs
(docs/performance.md, "Python and Dask"). Timings, not tests: run it on a quiet machine.

  1. one solve: bopbop.solve()'s wall time less the engine's own solve_time (measured inside
     solve_gait), over --solves solves of the reference gait;
  2. a sweep of a list: bopbop.sweep()'s wall time per gait less the engine's solve times;
  3. a --grid of gaits (10,000 by default: 100 periods x 100 lengths): bopbop.sweep in this
     process on every core, then bopbop.distributed.sweep on a local Dask cluster of two worker
     processes (single-threaded) and of one, each cluster started before the clock runs.

  PYTHONPATH=build/release/python /usr/bin/python3 bench/python_bench.py [--solves 50] [--grid 100] [--no-dask]
"""
import argparse
import os
import statistics
import time

import bopbop


def solve_overhead(solves):
    gait = bopbop.Gait()
    bopbop.solve(gait)  # the reference robot loaded, caches warm
    walls, engine = [], []
    for _ in range(solves):
        start = time.perf_counter()
        result = bopbop.solve(gait)
        walls.append(time.perf_counter() - start)
        engine.append(result.summary["solve_time"])
    overhead = [w - e for w, e in zip(walls, engine)]
    print("solve: engine %.2f ms (median of %d), Python's overhead %.1f us (median), %.2f %% of the solve"
          % (1e3 * statistics.median(engine), solves, 1e6 * statistics.median(overhead),
             100 * statistics.median(o / e for o, e in zip(overhead, engine))))


def sweep_overhead(count):
    gaits = bopbop.Grid({"step_length": bopbop.span(0.10, 0.10 + 0.001 * (count - 1), 0.001)}).gaits()
    start = time.perf_counter()
    points = bopbop.sweep(gaits, jobs=1)
    wall = time.perf_counter() - start
    engine = sum(p.summary["solve_time"] for p in points)
    print("sweep of %d gaits on one thread: %.2f ms a gait, of which %.1f us not the engine's solves (%.2f %%)"
          % (count, 1e3 * wall / count, 1e6 * (wall - engine) / count, 100 * (wall - engine) / engine))


def timed(label, run, size, reference=None):
    start = time.perf_counter()
    result = run()
    wall = time.perf_counter() - start
    solved = sum(p.ok for p in result)
    extra = "" if reference is None else ", %+.1f %% against %s" % (100 * (wall / reference[1] - 1), reference[0])
    print("%-44s %7.1f s, %.2f ms a gait, %d of %d solved%s" % (label, wall, 1e3 * wall / size, solved, size, extra))
    return label, wall


def grid_runs(side):
    import distributed
    import bopbop.distributed
    periods = bopbop.span(0.5, 0.5 + 0.007 * (side - 1), 0.007)
    lengths = bopbop.span(0.10, 0.10 + 0.002 * (side - 1), 0.002)
    grid = bopbop.Grid({"step_period": periods, "step_length": lengths})
    size = len(grid)
    print("grid: %d periods (%.3f to %.3f s) x %d lengths (%.3f to %.3f m), %d gaits, %d cores"
          % (len(periods), periods[0], periods[-1], len(lengths), lengths[0], lengths[-1], size, os.cpu_count()))
    local = timed("bopbop.sweep, one process, every core", lambda: bopbop.sweep(grid), size)
    path = os.path.dirname(os.path.dirname(os.path.abspath(bopbop.__file__)))
    walls = {}
    for workers in (2, 1):
        with distributed.LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                      dashboard_address=None, env={"PYTHONPATH": path}) as cluster:
            with distributed.Client(cluster) as client:
                client.run(lambda: bopbop.Model().path)  # each worker imports the package and loads the robot first
                label = "bopbop.distributed.sweep, %d worker process%s" % (workers, "es" if workers > 1 else "")
                walls[workers] = timed(label, lambda: bopbop.distributed.sweep(grid, client), size,
                                       local if workers == 2 else None)
    print("two worker processes against one: %.2fx as fast" % (walls[1][1] / walls[2][1]))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--solves", type=int, default=50)
    parser.add_argument("--sweep", type=int, default=200, help="gaits of the sweep of a list")
    parser.add_argument("--grid", type=int, default=100, help="periods and lengths of the grid (its side)")
    parser.add_argument("--no-dask", action="store_true", help="skip the grid runs")
    args = parser.parse_args()
    solve_overhead(args.solves)
    sweep_overhead(args.sweep)
    if not args.no_dask:
        grid_runs(args.grid)


if __name__ == "__main__":
    main()
