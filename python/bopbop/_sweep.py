"""bopbop.sweep and bopbop.Sweep: a list or a Grid of gaits solved on the engine's threads, the
results kept in grid order with their coordinates, and tables of any summary field as numpy
arrays of the grid's shape."""
import numpy

from . import _bopbop


class Sweep:
    """The points of a sweep (SweepPoint, in order) and the Grid they are the points of (None for
    a plain list of gaits). Indexing takes a flat index or, for a grid, a tuple of indices."""

    def __init__(self, points, grid=None):
        self.points = list(points)
        self.grid = grid
        expected = len(grid) if grid is not None else len(self.points)
        if len(self.points) != expected:
            raise ValueError("%d points for a grid of %d" % (len(self.points), expected))

    @property
    def shape(self):
        """The grid's shape, or (n,) for a list."""
        return self.grid.shape if self.grid is not None else (len(self.points),)

    def __len__(self):
        return len(self.points)

    def __iter__(self):
        return iter(self.points)

    def __getitem__(self, index):
        if isinstance(index, tuple):
            index = int(numpy.ravel_multi_index(index, self.shape))
        return self.points[index]

    def column(self, field):
        """The summary's `field` at every point, in the grid's shape; NaN where the gait was refused."""
        values = [p.summary[field] if p.ok else numpy.nan for p in self.points]
        return numpy.array(values, dtype=float).reshape(self.shape)

    @property
    def ok(self):
        """True where the gait was solved, in the grid's shape."""
        return numpy.array([p.ok for p in self.points], dtype=bool).reshape(self.shape)

    def coordinates(self, parameter):
        """The values of `parameter` at every point, in the grid's shape (from the gaits for a list)."""
        return numpy.array([p.gait[parameter] for p in self.points], dtype=float).reshape(self.shape)

    def best(self, field):
        """The solved point with the lowest `field`, and its index in the grid's shape."""
        table = self.column(field)
        if numpy.isnan(table).all():
            raise ValueError("no gait of the sweep was solved")
        index = numpy.unravel_index(int(numpy.nanargmin(table)), self.shape)
        return self[tuple(int(i) for i in index)], index

    def to_json(self):
        """The JSON text of `bopbop sweep --format json` (without its final newline)."""
        return _bopbop.sweep_json(self.points, self.grid)

    def to_csv(self):
        """The CSV of `bopbop sweep --format csv`."""
        return _bopbop.sweep_csv(self.points, self.grid)

    def __repr__(self):
        solved = sum(p.ok for p in self.points)
        return "<bopbop.Sweep %s, %d of %d solved>" % ("x".join(map(str, self.shape)), solved, len(self.points))


def gaits_of(gaits):
    """The gaits and the grid of a sweep's argument: a Grid, or any iterable of Gait."""
    if isinstance(gaits, _bopbop.Grid):
        return gaits.gaits(), gaits
    return list(gaits), None


def sweep(gaits, jobs=None, rate=250.0, model=None, samples=False):
    """Solves a Grid (or a list of Gait) on `jobs` of the engine's threads (None: every core) with
    the GIL released, warm-starting along the grid, as `bopbop sweep` does. A gait the engine
    refuses is a point with an error and does not stop the others. With samples=True each point
    keeps its Result (point.result) with its sample arrays."""
    points, grid = gaits_of(gaits)
    return Sweep(_bopbop.solve_many(points, jobs=jobs, rate=rate, model=model, samples=samples), grid)
