"""Readers of a run directory (greenpack run) and a sweep directory (greenpack sweep)."""
import json
import os

import numpy as np

try:  # a DataFrame when pandas is there; a numpy record array otherwise
    import pandas as _pandas
except ImportError:  # pragma: no cover - exercised by the tests with pandas hidden
    _pandas = None


def _json(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except FileNotFoundError:
        raise FileNotFoundError("%s: no such file (is %s a greenpack directory?)" % (path, os.path.dirname(path))) from None
    except json.JSONDecodeError as e:
        raise ValueError("%s: not valid JSON (%s)" % (path, e)) from None


def _csv(path):
    """A greenpack table: its header names the columns, values are numbers (nan for none)."""
    return np.atleast_1d(np.genfromtxt(path, delimiter=",", names=True, dtype=float, encoding="utf-8"))


class Field:
    """One component of a field file (response.npy and its .json): values[ix, iy, iz] is the node
    at (ix, iy, iz) * spacing + origin, a read-only numpy memmap."""

    def __init__(self, npy, component):
        meta = _json(npy + ".json")
        comps = meta["components"]
        if component not in comps:
            raise KeyError("%s holds the components %s, not %r (greenpack run --set output.field_components=... "
                           "chooses what a run keeps)" % (npy, " ".join(comps), component))
        data = np.load(npy, mmap_mode="r")
        if list(data.shape) != list(meta["shape"]):
            raise ValueError("%s has shape %s, its record says %s" % (npy, data.shape, meta["shape"]))
        self.values = data[..., comps.index(component)]
        self.component = component
        self.spacing = float(meta["spacing"])
        self.origin = np.array(meta["origin"], dtype=float)
        self.box_length = float(meta["box_length"])
        self.meta = meta

    @property
    def shape(self):
        return self.values.shape

    def axis(self, k):
        """The node coordinates along axis k (0 x, 1 y, 2 z), in d."""
        return self.origin[k] + self.spacing * np.arange(self.values.shape[k])


class Run:
    """A run directory: its record (run.json), its analysis tables and its fields."""

    def __init__(self, path):
        self.path = os.fspath(path)
        self.record = _json(os.path.join(self.path, "run.json"))
        if "error" in self.record:
            raise ValueError("%s records a failed run: %s" % (self.path, self.record["error"]))
        self._tables = None

    # the point's parameters and results, as run.json names them
    friction = property(lambda self: self.record["friction"])
    apparent_force = property(lambda self: self.record["apparent_force"])
    particles = property(lambda self: self.record["particles"])
    box_length = property(lambda self: self.record["box_length"])
    analysis = property(lambda self: self.record.get("analysis"))

    @property
    def x(self):
        """mu / F_app (the measured F_app): the variable the response collapses on."""
        return self.friction / self.apparent_force if self.apparent_force else float("nan")

    @property
    def tables(self):
        """Every table of analysis/ (shells, angular_scan, rho_z_map, ...) by its file's stem."""
        if self._tables is None:
            d = os.path.join(self.path, "analysis")
            names = sorted(f for f in os.listdir(d) if f.endswith(".csv")) if os.path.isdir(d) else []
            self._tables = {f[:-4]: _csv(os.path.join(d, f)) for f in names}
        return self._tables

    def field(self, component="zz", stem="response"):
        """A component of DIR/STEM.npy (default: sigma_zz of the response) as a Field."""
        npy = os.path.join(self.path, stem + ".npy")
        if not os.path.exists(npy):
            raise FileNotFoundError("%s: no such file (the run kept no .npy field: cg.save_field = \"npy\" keeps one)" % npy)
        return Field(npy, component)

    def __repr__(self):
        return "Run(%r, mu=%g, F_app=%g)" % (self.path, self.friction, self.apparent_force)


class Sweep:
    """A sweep directory (or any directory with a summary.json, such as results/NAME): the summary,
    the fits, and its points, each opened when first asked for."""

    def __init__(self, path):
        self.path = os.fspath(path)
        self.record = _json(os.path.join(self.path, "summary.json"))
        if self.record.get("schema") != 1:
            raise ValueError("%s/summary.json is not a sweep summary of schema 1 (run greenpack report on the sweep to remake it)" % self.path)
        self.fits = self.record["fits"]
        table = _csv(os.path.join(self.path, "summary.csv"))
        x = table["mu_over_force"] if "mu_over_force" in table.dtype.names else table["friction"] / table["apparent_force"]
        self.summary = (_pandas.DataFrame({n: table[n] for n in table.dtype.names}).assign(x=x) if _pandas is not None
                        else _with_x(table, x))
        self._points = {}

    @property
    def dirs(self):
        """The points' directories under points/, in the summary's order."""
        return [p["dir"] for p in self.record["points"]]

    def point(self, friction, force):
        """The point of this friction and target F_app, opened (a Run)."""
        for p in self.record["points"]:
            if np.isclose(p["friction"], friction, rtol=1e-9, atol=0) and np.isclose(p["force_target"], force, rtol=1e-9, atol=0):
                return self.open_point(p["dir"])
        raise KeyError("%s has no point mu = %g, F_app = %g" % (self.path, friction, force))

    def open_point(self, d):
        if d not in self._points:
            path = os.path.join(self.path, "points", d)
            if not os.path.isdir(path):
                raise FileNotFoundError("%s: no such point directory (a summary without its points: results/ keeps none)" % path)
            self._points[d] = Run(path)
        return self._points[d]

    def __len__(self):
        return len(self.record["points"])

    def __repr__(self):
        return "Sweep(%r, %d points)" % (self.path, len(self))


def _with_x(table, x):
    import numpy.lib.recfunctions as rf
    return rf.append_fields(table, "x", x, usemask=False, asrecarray=True)


def open_run(path):
    """The run directory PATH (greenpack run -o PATH) as a Run."""
    return Run(path)


def open_sweep(path):
    """The sweep directory PATH (greenpack sweep -o PATH), or a directory with a summary.json, as a Sweep."""
    return Sweep(path)
