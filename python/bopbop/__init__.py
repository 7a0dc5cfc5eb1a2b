"""BopBop from Python: the biped walking simulator of Pires and Lima on Vukobratovic's
semi-inverse method, its engine and studies called directly (pybind11), results as numpy arrays.

    import bopbop
    result = bopbop.solve(bopbop.Gait(step_period=0.8))     # one periodic gait
    result.q, result.power, result.summary["energy_per_metre"]
    grid = bopbop.Grid({"step_period": bopbop.span(0.6, 0.9, 0.05), "step_length": [0.15, 0.2, 0.25]})
    table = bopbop.sweep(grid).column("energy_per_metre")     # shape (7, 3)
    best = bopbop.optimize(["step_period"])                   # the cheapest period
    import bopbop.distributed                                 # the same sweeps on a Dask cluster

Every refusal is a GaitError (a ValueError) naming the field, with the command line's message.
"""
from ._bopbop import (  # noqa: F401  (the package's names)
    CRITERIA,
    WARM_CHAIN,
    Gait,
    GaitError,
    Grid,
    InfeasibleGait,
    Model,
    ModelError,
    Optimization,
    ParameterError,
    Result,
    SweepPoint,
    Walk,
    optimize,
    parameter_range,
    solve,
    solve_many,
    span,
)
from ._sweep import Sweep, sweep  # noqa: F401

__version__ = "0.1.0"
