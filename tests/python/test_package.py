"""The Python package against the command line: the same gait gives the same numbers to the last
digit, the same refusals with the same messages; the sample arrays are views of the engine's
buffers; a sweep runs with the GIL released; grids keep their coordinates; the online stage
steps from Python."""
import gc
import importlib.util
import json
import math
import os
import pickle
import tempfile
import threading
import time

import numpy
import pytest

import bopbop
from support import SOURCE, cli, cli_json, untimed, without_column

MODELS = os.path.join(SOURCE, "models")

# Tolerances, each with its reason (everything else is compared exactly).
WALK_CSV_REL = 1e-9  # `bopbop walk --format csv` prints 10 significant digits
WALK_CSV_ABS = 1e-12  # ... and values near zero lose their relative digits
SOLVER_NOISE = 1e-9  # the search's own threshold: Newton's residual 1e-9 makes smaller differences noise
RESET_ATOL = 1e-7  # rad: a walk reset is solved warm from where it was, a fresh one cold (Newton's tolerance)
FLOAT_REL = 1e-15  # one or two roundings of a double
REFERENCE_MASS = 30.0  # kg, the reference robot (models/bopbop.urdf) ...
MASS_ABS = 0.5  # ... within its segments' rounding
PUSH_AHEAD = 2e-5  # m: a 5 N push for 0.1 s moves the centre of mass forward at least this much
GIL_TICKS = 20  # the other thread's 1 ms ticks during a ~0.2 s sweep; with the GIL held it gets none


def schedule_file(schedule):
    f = tempfile.NamedTemporaryFile("w", suffix=".json", delete=False)
    json.dump(schedule, f)
    f.close()
    return f.name


# ---- solve ----------------------------------------------------------------------------------

def test_solve_equals_the_cli_json_to_the_last_digit():
    schedule = [{"until": 0.3, "x": -0.01, "y": 0.005}, {"until": 1.0, "x": 0.02}]
    expected = cli_json("solve", "--period", "0.8", "--length", "0.22", "--zmp", schedule_file(schedule),
                        "--rate", "100", "--format", "json")
    gait = bopbop.Gait(step_period=0.8, step_length=0.22, zmp_schedule=schedule)
    result = bopbop.solve(gait, rate=100)
    samples = expected["samples"]
    for name in ("t", "q", "qd", "qdd", "torque", "power", "zmp", "com", "pen"):
        array = getattr(result, name)
        assert array.shape == numpy.array(samples[name]).shape, name
        assert numpy.array_equal(array, numpy.array(samples[name])), name  # exactly: JSON keeps every digit
    assert result.joints == expected["joints"]
    assert result.q.shape == (81, 8)
    assert result.support_foot == expected["support_foot"] and result.frame == expected["frame"]
    assert list(result.summary) == list(expected["summary"])  # the same names, in the same order
    assert untimed(result.summary) == untimed(expected["summary"])
    assert result.gait.to_dict() == expected["gait"]
    assert untimed(result.to_dict()) == untimed(expected)


def test_a_model_folder_and_a_urdf_give_the_reference_robot():
    reference = bopbop.solve(rate=50)
    for model in (bopbop.Model(MODELS), bopbop.Model(os.path.join(MODELS, "bopbop.urdf"))):
        assert model.joints == reference.joints
        assert numpy.array_equal(bopbop.solve(model=model, rate=50).torque, reference.torque)
    assert bopbop.Model().mass == pytest.approx(REFERENCE_MASS, abs=MASS_ABS)


def test_a_body_from_parameters_solves_as_the_cli_body_and_pickles_by_its_parameters():
    model = bopbop.Model(body={"height": 1.6, "mass": 60})
    assert model.mass == pytest.approx(60.0, abs=MASS_ABS) and model.body == {"height": 1.6, "mass": 60.0}
    assert "bopbop-body: height=1.6 m mass=60 kg" in model.urdf
    expected = cli_json("solve", "--body", "height=1.6,mass=60", "--rate", "50", "--format", "json")
    result = bopbop.solve(model=model, rate=50)
    assert numpy.array_equal(result.torque, numpy.array(expected["samples"]["torque"]))
    again = pickle.loads(pickle.dumps(model))
    assert again.body == model.body and numpy.array_equal(bopbop.solve(model=again, rate=50).torque, result.torque)
    with pytest.raises(bopbop.ParameterError) as refused:
        bopbop.Model(body={"height": 1.6, "hip_width": 0.6})
    assert refused.value.field == "hip_width" and "0.04 to 0.3 of the height 1.6 m" in str(refused.value)
    with pytest.raises(bopbop.ParameterError) as refused:
        bopbop.Model(body={"size": 2})
    assert refused.value.field == "size"


def test_the_sample_arrays_are_views_of_the_engine_buffer():
    result = bopbop.solve()
    q = result.q
    assert not q.flags.owndata and q.base is result  # numpy views the Result's own buffer
    assert q.__array_interface__["data"][0] == result.q.__array_interface__["data"][0]  # the same buffer each time
    assert not q.flags.writeable
    with pytest.raises(ValueError):
        q[0, 0] = 1.0
    copy = numpy.array(q)
    del result
    gc.collect()
    assert numpy.array_equal(q, copy)  # the view keeps the solution alive


# ---- refusals -------------------------------------------------------------------------------

def cli_refusal(args):
    """The CLI's exit status and its message, without the 'bopbop solve: ' prefix."""
    status, _, err = cli("solve", "--format", "summary", *args, check=False)
    return status, err.strip().split(": ", 1)[1]


REFUSED = [  # (gait fields, the CLI's flags, the refused field)
    ({"step_period": 0.49}, ["--period", "0.49"], "step_period"),
    ({"step_period": 1.21}, ["--period", "1.21"], "step_period"),
    ({"step_length": 0.04}, ["--length", "0.04"], "step_length"),
    ({"step_length": 0.35}, ["--length", "0.35"], "step_length"),
    ({"zmp_schedule": [{"until": 0.5, "x": 0}, {"until": 0.4, "x": 0}, {"until": 1, "x": 0}]}, None,
     "zmp_schedule[1].until"),
    ({"zmp_schedule": [{"until": 0.9, "x": 0}]}, None, "zmp_schedule[0].until"),
    ({"zmp_schedule": [{"until": 1, "x": 0.2}]}, None, "zmp_schedule[0].x"),
    ({"zmp_schedule": [{"until": 1, "x": 0, "y": 0.05}]}, None, "zmp_schedule[0].y"),
    ({"zmp_schedule": [{"until": 1}]}, None, "zmp_schedule[0].x"),
    ({"zmp_schedule": [{"until": 1, "x": 0, "z": 0}]}, None, "zmp_schedule[0].z"),
    ({"zmp_schedule": [{"until": (i + 1) / 17, "x": 0} for i in range(17)]}, None, "zmp_schedule"),
]


@pytest.mark.parametrize("fields,flags,field", REFUSED)
def test_every_gait_the_cli_refuses_is_refused_with_its_message(fields, flags, field):
    if flags is None:
        flags = ["--zmp", schedule_file(fields["zmp_schedule"])]
    status, message = cli_refusal(flags)
    assert status == 2
    with pytest.raises(bopbop.ParameterError) as refused:
        bopbop.solve(bopbop.Gait(**fields))  # refused by Gait() itself, or by the body's sole at the solve
    assert isinstance(refused.value, ValueError)
    assert refused.value.field == field
    assert refused.value.code == "invalid_parameter"
    assert message.endswith(str(refused.value))  # --zmp prefixes its own name


def test_an_infeasible_gait_is_refused_as_the_cli_refuses_it():
    flags = ["--period", "0.5", "--length", "0.34", "--zmp",
             schedule_file([{"until": 1, "x": 0.076, "y": -0.0275}])]
    status, message = cli_refusal(flags)
    assert status == 3
    gait = bopbop.Gait(step_period=0.5, step_length=0.34, zmp_schedule=[{"until": 1, "x": 0.076, "y": -0.0275}])
    with pytest.raises(bopbop.InfeasibleGait) as refused:
        bopbop.solve(gait)
    assert isinstance(refused.value, bopbop.GaitError) and refused.value.field is None
    assert message == "infeasible gait: " + str(refused.value)


def test_other_bad_arguments_name_their_field():
    cases = [
        (lambda: bopbop.Gait(step_period="0.8"), "step_period", "must be a number"),
        (lambda: bopbop.Gait.from_dict({"speed": 1}), "speed", "unknown field speed"),
        (lambda: bopbop.Gait().replace(cadence=1), "cadence", "unknown gait parameter"),
        (lambda: bopbop.Gait().replace(**{"zmp_schedule[3].x": 0.0}), "zmp_schedule[3].x", "segment 3"),
        (lambda: bopbop.solve(rate=5), "rate", "between 10 and 5000 Hz"),
        (lambda: bopbop.sweep([bopbop.Gait()], jobs=0), "jobs", "between 1 and 256"),
        (lambda: bopbop.Grid({"step_period": [0.7], "step_length": [0.2], "cadence": [1.0]}), "cadence", "unknown"),
        (lambda: bopbop.Grid([("step_period", [0.7]), ("step_period", [0.8])]), "step_period", "two axes"),
        (lambda: bopbop.Grid({"step_period": []}), "step_period", "no values"),
        (lambda: bopbop.span(1.0, 0.5, 0.1), "span", "FROM <= TO"),
        (lambda: bopbop.optimize([]), "vary", "at least one"),
        (lambda: bopbop.optimize(["step_length"], speed=0.3), "step_length", "speed"),
        (lambda: bopbop.optimize({"step_period": (0.3, 0.9)}), "step_period", "between 0.5 and 1.2 s"),
        (lambda: bopbop.optimize(criterion="cost"), "criterion", "energy_per_metre"),
        (lambda: bopbop.Walk().push([2000, 0, 0], 0.1), "force", "1000"),
    ]
    for call, field, words in cases:
        with pytest.raises(bopbop.ParameterError) as refused:
            call()
        assert refused.value.field == field, refused.value
        assert words in str(refused.value)
    with pytest.raises(bopbop.ModelError) as refused:
        bopbop.Model("/nonexistent/models")
    assert "/nonexistent/models" in str(refused.value)


def test_gaits_and_points_pickle_exactly():
    gait = bopbop.Gait(step_period=0.1 + 0.7, zmp_schedule=[{"until": 1.0 / 3.0, "x": 0.01}, {"until": 1, "x": 0}])
    assert pickle.loads(pickle.dumps(gait)) == gait
    model = pickle.loads(pickle.dumps(bopbop.Model(MODELS)))
    assert model.path == MODELS and pickle.loads(pickle.dumps(bopbop.Model())).path == bopbop.Model().path
    point = bopbop.sweep([gait])[0]
    again = pickle.loads(pickle.dumps(point))
    assert again.gait == gait and again.summary == point.summary and again.error is None


# ---- sweeps and grids -----------------------------------------------------------------------

def test_a_grid_sweep_equals_the_cli_point_by_point():
    expected = cli_json("sweep", "--period", "0.6:0.8:0.1", "--length", "0.15:0.25:0.05",
                        "--zmp-x", "1=-0.01:0.01:0.02",
                        "--rate", "50")
    grid = bopbop.Grid({"step_period": bopbop.span(0.6, 0.8, 0.1), "step_length": bopbop.span(0.15, 0.25, 0.05),
                        "zmp_schedule[1].x": bopbop.span(-0.01, 0.01, 0.02)})
    result = bopbop.sweep(grid, rate=50)
    assert result.shape == (3, 3, 2) and len(result) == 18
    assert untimed(json.loads(result.to_json())) == untimed(expected)
    for point, item in zip(result, expected["results"]):
        assert untimed(point.summary) == untimed(item["summary"])
    status, csv, _ = cli("sweep", "--period", "0.6:0.8:0.1", "--length", "0.15:0.25:0.05", "--zmp-x",
                         "1=-0.01:0.01:0.02", "--rate", "50", "--format", "csv")
    assert without_column(result.to_csv(), "solve_time") == without_column(csv, "solve_time")
    assert csv.splitlines()[0].startswith("step_period,step_length,zmp_schedule[1].x,converged,")


def test_grid_order_coordinates_and_tables():
    grid = bopbop.Grid({"step_period": [0.6, 0.7, 0.8], "step_length": [0.2, 0.36]})  # 0.36 m is out of range
    gaits = grid.gaits()
    assert [(g.step_period, g.step_length) for g in gaits] == [(t, s) for t in (0.6, 0.7, 0.8) for s in (0.2, 0.36)]
    assert grid.coordinates(3) == (0.7, 0.36)
    result = bopbop.sweep(grid)
    table = result.column("mean_power")
    assert table.shape == (3, 2)
    assert numpy.isnan(table[:, 1]).all() and not numpy.isnan(table[:, 0]).any()
    assert result[2, 1].error["field"] == "step_length" and result[2, 1].error["code"] == "invalid_parameter"
    assert table[1, 0] == bopbop.solve(bopbop.Gait(step_period=0.7, step_length=0.2)).summary["mean_power"]
    assert numpy.array_equal(result.coordinates("step_period")[:, 0], [0.6, 0.7, 0.8])
    best, index = result.best("energy_per_metre")
    assert best.summary["energy_per_metre"] == numpy.nanmin(result.column("energy_per_metre"))
    assert best.gait.step_period == [0.6, 0.7, 0.8][index[0]]


def test_the_results_do_not_depend_on_the_threads():
    gaits = bopbop.Grid({"step_length": bopbop.span(0.10, 0.30, 0.005)}).gaits()  # 41 gaits: three chains
    one, two = bopbop.sweep(gaits, jobs=1), bopbop.sweep(gaits, jobs=2)
    assert [untimed(p.summary) for p in one] == [untimed(p.summary) for p in two]


def test_samples_kept_by_a_sweep_are_the_solve_results():
    gaits = [bopbop.Gait(step_length=0.2), bopbop.Gait(step_length=0.21)]
    points = bopbop.sweep(gaits, samples=True, rate=50)
    assert points[1].result.q.shape == (39, 8)
    assert bopbop.sweep(gaits)[0].result is None


def test_the_gil_is_released_during_a_sweep():
    ticks, stop = [], threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.001)

    counter = threading.Thread(target=count)
    counter.start()
    try:
        start = time.monotonic()
        bopbop.sweep(bopbop.Grid({"step_length": bopbop.span(0.10, 0.30, 0.004)}).gaits(), jobs=1)  # 51 gaits, ~0.2 s
        end = time.monotonic()
    finally:
        stop.set()
        counter.join()
    during = [t for t in ticks if start < t < end]
    # With the GIL held the counter could not run at all while the engine worked.
    assert len(during) >= GIL_TICKS, "the other Python thread ran %d times in %.3f s" % (len(during), end - start)


# ---- the online stage -----------------------------------------------------------------------

def cli_walk_frames(steps, *flags):
    _, out, _ = cli("walk", "--steps", str(steps), "--format", "csv", *flags)
    rows = [line for line in out.splitlines() if not line.startswith("#")]
    header = rows[0].split(",")
    return header, [row.split(",") for row in rows[1:]]


def test_walk_frames_equal_bopbop_walk():
    header, rows = cli_walk_frames(2)
    frames = bopbop.Walk().advance(len(rows) / 60.0)
    assert len(frames.time) == len(rows)
    column = {name: i for i, name in enumerate(header)}
    for k in (0, len(rows) // 2, len(rows) - 1):
        row = rows[k]
        assert frames.index[k] == int(row[column["index"]]) and frames.step[k] == int(row[column["step"]])
        assert frames.support_foot[k] == row[column["support"]]
        for i, joint in enumerate(frames.joints):
            assert frames.q[k, i] == pytest.approx(float(row[column["q:" + joint]]), rel=WALK_CSV_REL, abs=WALK_CSV_ABS)
        for i, axis in enumerate("xyz"):
            assert frames.zmp[k, i] == pytest.approx(float(row[column["zmp_" + axis]]),
                                                     rel=WALK_CSV_REL, abs=WALK_CSV_ABS)
            link = frames.links.index("pelvis")
            assert frames.link_position[k, link, i] == pytest.approx(float(row[column["pelvis:" + axis]]),
                                                                     rel=WALK_CSV_REL, abs=WALK_CSV_ABS)


def test_a_walk_is_pushed_changed_and_reset():
    calm, pushed, shoved = bopbop.Walk(), bopbop.Walk(), bopbop.Walk()
    for walk in (calm, pushed, shoved):
        walk.advance(0.5)
    pushed.push([5.0, 0.0, 0.0], 0.1)
    shoved.push([200.0, 0.0, 0.0], 0.2)
    a, b, c = calm.advance(0.5), pushed.advance(0.5), shoved.advance(0.5)
    ahead = b.com[:, 0] - a.com[:, 0]
    assert (ahead[:6] > 0).all() and ahead.max() > PUSH_AHEAD  # pushed forward, then the feedback takes it back
    assert not pushed.status["tipping"]
    assert shoved.status["tipping"] and c.tipping[-1] and "ZMP left" in shoved.status["tipping_reason"]
    longer = bopbop.Gait(step_length=0.22)
    solved = calm.change_gait(longer)
    calm.advance(1 / 60)  # the Director takes its mailbox at the next tick
    assert solved.summary["converged"] and calm.status["pending"] == longer
    frames = calm.advance(1.0)
    assert calm.status["gait"] == longer and calm.status["pending"] is None
    assert frames.step[-1] > frames.step[0]
    calm.reset()
    again, fresh = calm.advance(0.1), bopbop.Walk(longer).advance(0.1)
    assert numpy.array_equal(again.time, fresh.time) and numpy.array_equal(again.index, fresh.index)
    assert numpy.allclose(again.q, fresh.q, atol=RESET_ATOL)  # back to its start (solved warm there, cold here)


# ---- the cheapest gait ----------------------------------------------------------------------

def test_a_walk_on_a_mismatched_robot_walks_otherwise_and_bad_fields_are_named():
    heavy = [{"link": "trunk", "mass_scale": 1.15, "com_shift": [0.02, 0, 0]}]
    mismatched = bopbop.Walk(mismatch=heavy).advance(5.0)
    nominal = bopbop.Walk().advance(5.0)
    assert not mismatched.tipping.any()
    assert numpy.abs(mismatched.com - nominal.com).max() > 1e-3  # m: the simulated robot is not the model
    with pytest.raises(bopbop.ParameterError) as refused:
        bopbop.Walk(mismatch=[{"link": "trunk", "mass_scale": 5}])
    assert refused.value.field == "mismatch[0].mass_scale" and "0.5 and 2" in str(refused.value)


def test_a_mismatch_set_on_a_walk_takes_effect_and_none_goes_back():
    walk, nominal = bopbop.Walk(), bopbop.Walk()
    walk.advance(0.5)
    nominal.advance(0.5)
    walk.set_mismatch([{"link": "trunk", "mass_scale": 1.15, "com_shift": [0.02, 0, 0]}])
    frames, plain = walk.advance(2.0), nominal.advance(2.0)
    assert walk.status["mismatch"][0]["link"] == "trunk"
    assert not frames.tipping.any()
    assert numpy.abs(frames.com - plain.com).max() > 1e-3  # m: the simulated robot changed
    walk.set_mismatch([])
    walk.advance(0.1)
    assert walk.status["mismatch"] == []
    with pytest.raises(bopbop.ParameterError) as refused:
        walk.set_mismatch([{"link": "tail"}])
    assert refused.value.field == "mismatch[0].link"


def test_sensor_noise_on_the_feedback_walks_as_bopbop_walk_noise_and_the_same_seed_again():
    noise = {"encoder_angle": 0.0005, "encoder_rate": 0.005, "cop": 0.002, "seed": 11}
    header, rows = cli_walk_frames(2, "--noise", json.dumps(noise))
    column = {name: i for i, name in enumerate(header)}
    walks = [bopbop.Walk() for _ in range(3)]
    for walk, seed in zip(walks, (11, 11, 12)):
        walk.set_noise(dict(noise, seed=seed))
    first, again, other = (walk.advance(len(rows) / 60.0) for walk in walks)
    assert walks[0].status["noise"]["seed"] == 11
    for k in (len(rows) // 2, len(rows) - 1):  # the CLI, in a process of its own, read the same noise
        for i, joint in enumerate(first.joints):
            assert first.q[k, i] == pytest.approx(float(rows[k][column["q:" + joint]]), rel=WALK_CSV_REL,
                                                  abs=WALK_CSV_ABS)
    assert numpy.array_equal(first.q, again.q) and not numpy.array_equal(first.q, other.q)
    plain = bopbop.Walk().advance(len(rows) / 60.0)
    assert numpy.abs(first.q - plain.q).max() > 1e-4  # rad: the feedback read the noise
    walks[0].set_noise(None)
    walks[0].advance(0.1)
    assert walks[0].status["noise"] is None
    with pytest.raises(bopbop.ParameterError) as refused:
        walks[0].set_noise({"cop": 1.0})
    assert refused.value.field == "noise.cop"


def test_a_python_controller_adding_nothing_walks_as_the_built_in_control_and_reads_the_sensors():
    seen = []

    def nothing(readings):
        seen.append(readings)
        return [0.0] * 8

    driven, alone = bopbop.Walk(), bopbop.Walk()
    driven.take_control(nothing, rate=250)
    a, b = driven.advance(2.0), alone.advance(2.0)
    assert numpy.array_equal(a.q, b.q)  # bit for bit: the feedback is on and nothing is added
    assert driven.status["controller"]["in_charge"] == "external"
    assert driven.status["controller"]["answers"] == len(seen)
    times = numpy.array([r["time"] for r in seen])
    assert numpy.allclose(numpy.diff(times), 1 / 250, rtol=0, atol=1e-12)
    first = seen[0]
    assert first["q"].shape == (8,) and first["imu"]["orientation"].shape == (4,)
    assert abs(numpy.linalg.norm(first["imu"]["orientation"]) - 1) < 1e-12
    assert numpy.allclose(first["q"], first["reference"]["q"], atol=1e-9)  # it starts on its reference
    assert first["sole"]["normal_force"] > 100  # N: the robot stands on the sole


def test_a_python_controller_with_the_feedback_off_is_what_keeps_the_robot_up():
    walk = bopbop.Walk()
    walk.take_control(lambda r: {}, feedback=False)  # the solved torques alone: open loop
    frames = walk.advance(3.0)
    assert frames.tipping.any()


def test_seeded_noise_repeats_and_a_raising_controller_hands_back_with_its_exception():
    def run():
        seen = []
        walk = bopbop.Walk()
        walk.take_control(lambda r: seen.append(r["q"]) or {}, rate=100,
                          noise={"encoder_angle": 0.002, "seed": 9})
        walk.advance(0.5)
        return numpy.array(seen)
    first, second = run(), run()
    assert numpy.array_equal(first, second)
    assert numpy.abs(first[0]).max() > 0

    walk = bopbop.Walk()

    def breaks(readings):
        if readings["time"] > 0.2:
            raise ValueError("my controller broke")
        return {"waist_pitch": 0.0}
    walk.take_control(breaks)
    with pytest.raises(ValueError, match="my controller broke"):
        walk.advance(1.0)
    assert walk.status["controller"]["in_charge"] == "built-in"
    assert walk.status["controller"]["released"] == "the controller raised an exception"
    assert not walk.advance(1.0).tipping.any()  # the built-in control walks on
    walk.take_control(lambda r: {"neck": 1.0})
    with pytest.raises(bopbop.ParameterError) as refused:
        walk.advance(0.1)
    assert refused.value.field == "torque.neck"
    with pytest.raises(bopbop.ParameterError) as refused:
        walk.take_control(lambda r: {}, rate=300)
    assert refused.value.field == "rate"
    with pytest.raises(bopbop.ParameterError) as refused:
        walk.take_control(lambda r: {}, noise={"cop": -1})
    assert refused.value.field == "noise.cop"


def test_optimize_equals_the_cli():
    expected = cli_json("optimize", "--vary", "step_period", "--criterion", "positive_work_per_metre")
    found = bopbop.optimize(["step_period"], criterion="positive_work_per_metre")
    assert untimed(found.to_dict()) == untimed(expected)
    assert found.optimum.gait.step_period == expected["optimum"]["gait"]["step_period"]
    assert found.value == pytest.approx(found.optimum.summary["mean_positive_power"] * found.optimum.gait.step_period
                                        / found.optimum.gait.step_length, rel=FLOAT_REL)


def test_the_optimum_is_lower_than_its_neighbours():
    found = bopbop.optimize({"zmp_schedule[1].x": None, "step_period": (0.6, 0.9)}, criterion="energy_per_metre",
                            tolerance=0.002)
    assert found.stop == "converged" and found.value < found.reference_value
    # The last poll found nothing better one step away along any axis (solved cold here).
    for bound in found.bounds:
        for sign in (-1, 1):
            value = found.optimum.gait[bound["parameter"]] + sign * found.step * (bound["max"] - bound["min"])
            if bound["min"] <= value <= bound["max"]:
                neighbour = bopbop.solve(found.optimum.gait.replace(**{bound["parameter"]: value}))
                assert neighbour.summary["energy_per_metre"] >= found.value * (1 - SOLVER_NOISE), (bound, value)
    assert [p["value"] for p in found.path] == sorted((p["value"] for p in found.path), reverse=True)


def test_a_fixed_speed_holds_l_over_t():
    found = bopbop.optimize(["step_period"], speed=0.25, criterion="mean_power")
    for step in found.path:
        assert step["gait"].step_length == pytest.approx(0.25 * step["gait"].step_period, rel=FLOAT_REL)
    assert math.isclose(found.optimum.gait.step_length / found.optimum.gait.step_period, 0.25, rel_tol=FLOAT_REL)


def example_controller():
    """examples/controller.py as a module (it is a script, not a package's)."""
    path = os.path.join(SOURCE, "examples", "controller.py")
    spec = importlib.util.spec_from_file_location("example_controller", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def by_joint(readings, joints):
    """Walk.take_control's readings (arrays in the actuated order) as /controller sends them (by joint name)."""
    named = lambda values: dict(zip(joints, (float(v) for v in values)))  # noqa: E731
    return {"support_foot": readings["support_foot"], "q": named(readings["q"]), "qd": named(readings["qd"]),
            "reference": {"q": named(readings["reference"]["q"]), "qd": named(readings["reference"]["qd"])},
            "sole": {"cop": [float(c) for c in readings["sole"]["cop"]]},
            "imu": {"rate": [float(w) for w in readings["imu"]["rate"]]}}


@pytest.mark.parametrize("push_at, impulse", [(1.7, 3.8), (1.8, 4.0), (1.8, 4.2)])
def test_the_example_recovery_law_walks_on_after_a_push_the_built_in_feedback_cannot_hold(push_at, impulse):
    # Sideways, towards the swing foot, spread over 0.2 s, early in the right foot's support (1.5 to
    # 2.25 s): the same push at the same instant, with no noise; docs/online.md gives the physics.
    model = bopbop.Model()
    joints = list(model.joints)
    example = example_controller()

    def walk(law):
        w = bopbop.Walk(model=model)
        if law:
            w.take_control(lambda r: law(by_joint(r, joints)), rate=law.rate, feedback=law.feedback)
        w.advance(push_at)
        w.push([0.0, impulse / 0.2, 0.0], 0.2)
        frames = w.advance(3.5)
        return w.status, frames

    built_in, _ = walk(None)
    assert built_in["tipping"], "the built-in feedback held this push: it is no test of recovery"
    recovered, frames = walk(example.Recovery(model.sole))
    assert not recovered["tipping"], recovered["tipping_reason"]
    assert recovered["step"] >= 6  # four more steps walked after the push's step
    # Walked, not held up: the pelvis went on forward, a step length a step.
    pelvis = list(model.links).index("pelvis")
    assert frames.link_position[-1, pelvis, 0] - frames.link_position[0, pelvis, 0] > 3 * 0.15
