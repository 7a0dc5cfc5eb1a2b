"""bopbop.distributed on a real cluster: the `dask scheduler` and two `dask worker` processes on
127.0.0.1, each a process of its own (no LocalCluster). The cluster's sweep equals the local one
gait by gait, also when a worker is killed in the middle; `python3 -m bopbop sweep --scheduler`
writes the command line's CSV and JSON; with no scheduler a local cluster does the same."""
import json
import os
import signal
import subprocess
import tempfile
import time

import distributed
import pytest

import bopbop
import bopbop.distributed
from support import cli, untimed, without_column

DASK = "/usr/bin/dask"
WORKERS = 2


class Cluster:
    """A scheduler and WORKERS single-threaded workers (no nanny: a killed worker stays dead)."""

    def __init__(self):
        self.dir = tempfile.mkdtemp(prefix="bopbop-dask-")
        self.file = os.path.join(self.dir, "scheduler.json")
        self.log = open(os.path.join(self.dir, "dask.log"), "ab")
        self.scheduler = self.start("scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                                    "--scheduler-file", self.file)
        self.address = self.wait_for_address()
        self.workers = [self.start("worker", self.address, "--nthreads", "1", "--no-nanny", "--no-dashboard",
                                   "--host", "127.0.0.1", "--name", "worker-%d" % i, "--local-directory", self.dir)
                        for i in range(WORKERS)]
        self.client = distributed.Client(self.address, timeout="30s")
        self.client.wait_for_workers(WORKERS, timeout=60)

    def start(self, *args):
        return subprocess.Popen([DASK, *args], stdout=self.log, stderr=self.log)  # PYTHONPATH: the package

    def wait_for_address(self, timeout=60):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if os.path.exists(self.file):
                try:
                    with open(self.file) as f:
                        return json.load(f)["address"]
                except ValueError:
                    pass  # still being written
            time.sleep(0.1)
        raise RuntimeError("dask scheduler wrote no address in %d s" % timeout)

    def stop(self):
        self.client.close()
        for process in self.workers + [self.scheduler]:
            if process.poll() is None:
                process.terminate()
        for process in self.workers + [self.scheduler]:
            process.wait(30)
        self.log.close()


@pytest.fixture(scope="module")
def cluster():
    c = Cluster()
    yield c
    c.stop()


def assert_same_points(got, expected):
    assert len(got) == len(expected)
    for a, b in zip(got, expected):
        assert a.gait == b.gait
        assert untimed(a.summary) == untimed(b.summary), a.gait
        assert a.error == b.error


SWEEP_FLAGS = ["sweep", "--period", "0.6:0.8:0.1", "--length", "0.15:0.25:0.05", "--zmp-x", "1=-0.01:0.01:0.02",
               "--rate", "50"]


def test_python_m_bopbop_sweep_writes_the_cli_csv_and_json(cluster):
    for form in ("csv", "json"):
        _, expected, _ = cli(*SWEEP_FLAGS, "--format", form)
        done = subprocess.run(["/usr/bin/python3", "-m", "bopbop", *SWEEP_FLAGS, "--format", form,
                               "--scheduler", cluster.address, "--batch", "5"], capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        if form == "csv":
            assert without_column(done.stdout, "solve_time") == without_column(expected, "solve_time")
        else:
            assert untimed(json.loads(done.stdout)) == untimed(json.loads(expected))


def test_bad_arguments_are_refused_as_the_cli_refuses_them():
    for flags in (["--period", "0.6:0.5:0.1"], ["--length", "0.2", "--zmp-x", "7=0:0.01:0.01"],
                  ["--length", "0.40", "--period", "0.6:0.8:0.1"], ["--period", "0.75"]):
        status, _, err = cli("sweep", *flags, check=False)
        done = subprocess.run(["/usr/bin/python3", "-m", "bopbop", "sweep", *flags], capture_output=True, text=True)
        assert status == done.returncode == 2, flags
        assert done.stderr.split(": ", 1)[1] == err.split(": ", 1)[1], flags


def test_the_cluster_sweep_equals_the_local_sweep_with_a_worker_killed(cluster):
    grid = bopbop.Grid({"step_period": bopbop.span(0.55, 1.15, 0.04), "step_length": bopbop.span(0.10, 0.34, 0.02)})
    killed = []

    held = []  # the batches the killed worker was solving or had queued

    def kill_a_worker(done, total):
        if not killed:
            workers = cluster.client.scheduler_info()["workers"]
            address = next(a for a, w in workers.items() if w["name"] == "worker-0")
            held.extend(cluster.client.processing([address])[address])
            os.kill(cluster.workers[0].pid, signal.SIGKILL)
            killed.append(done)

    batch = bopbop.WARM_CHAIN  # 13 batches: the killed worker holds some of them
    got = bopbop.distributed.sweep(grid, cluster.client, batch=batch, progress=kill_a_worker)
    assert killed and killed[0] < len(grid) // 2  # killed with most of the grid still to solve
    assert held, "the killed worker held no batch: the test would prove nothing"
    assert cluster.workers[0].wait(10) == -signal.SIGKILL
    assert len(cluster.client.scheduler_info()["workers"]) == WORKERS - 1
    assert got.shape == grid.shape == (16, 13)
    assert_same_points(got, bopbop.sweep(grid))


def test_with_no_scheduler_a_local_cluster_sweeps():
    infeasible = bopbop.Gait(step_period=0.5, step_length=0.34, zmp_schedule=[{"until": 1, "x": 0.076, "y": -0.0275}])
    gaits = bopbop.Grid({"step_length": bopbop.span(0.15, 0.25, 0.01)}).gaits() + [infeasible]
    got = bopbop.distributed.sweep(gaits, batch=4)
    assert_same_points(got, bopbop.sweep(gaits))
    assert got[len(gaits) - 1].error["code"] == "infeasible"
    with pytest.raises(bopbop.ParameterError) as refused:
        bopbop.distributed.sweep(gaits, batch=0)
    assert refused.value.field == "batch"
