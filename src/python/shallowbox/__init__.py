"""shallowbox from Python: scenes, the maps tier, the lattice model, the analysis, run directories.

Units as everywhere in shallowbox: lengths in sigma, masses in m_L, times in 1/omega (phases in
rad, periods in T = 2 pi / omega), velocities in sigma omega, energies in m_L (sigma omega)^2.

    >>> import shallowbox as sb
    >>> s = sb.Scene.load("models/S2_A0.062.toml", set={"drive.amplitude": 0.058})
    >>> [o.vertical_energy for o in sb.fixed_points(s, species="heavy") if o.stable]
    >>> run = sb.open_run("runs/validation/train_062")
    >>> sb.regularity(run["E_Hh"], run.scene)

Bad input raises SceneError (a scene the loader refuses; .messages holds one line per
problem, as `shallowbox check` prints them) or InputError (its base, any other bad input).
"""

import json
import os

import numpy as np

from ._shallowbox import (  # noqa: F401  (the compiled core)
    InputError,
    PeriodicOrbit,
    Scene,
    SceneError,
    __version__,
    bursts,
    continue_branch,
    fixed_points,
    interval_statistics,
    probe_cluster,
    regularity,
    scan,
    welch,
)
from . import _shallowbox

__all__ = [
    "InputError", "SceneError", "Scene", "PeriodicOrbit", "Table", "Run", "__version__",
    "fixed_points", "continue_branch", "scan", "run_lattice", "bursts", "interval_statistics",
    "regularity", "welch", "probe_cluster", "open_run", "simulate", "resume", "read_csv",
]


class Table:
    """Columns of one row per period (or per time unit of a gas run): table["E_Hh"] is a numpy
    array; table.units["E_Hh"] its units, table.meanings["E_Hh"] what it is."""

    def __init__(self, columns, units, meanings):
        self.columns = dict(columns)
        self.units = dict(units)
        self.meanings = dict(meanings)

    def __getitem__(self, name):
        try:
            return self.columns[name]
        except KeyError:
            raise KeyError(f"{name}: no such column; columns: {', '.join(self.columns)}") from None

    def __contains__(self, name):
        return name in self.columns

    def __len__(self):
        return len(next(iter(self.columns.values()))) if self.columns else 0

    def keys(self):
        return self.columns.keys()

    def __repr__(self):
        return f"<shallowbox.Table {len(self)} rows: {', '.join(self.columns)}>"


def read_csv(path):
    """A CSV file the toolkit wrote (continue, scan, lattice-scan, spectrum, validate, ...) as a
    Table by column name: "vertical_energy[m_L*(sigma*omega)^2]" is table["vertical_energy"]
    with table.units["vertical_energy"] = "m_L*(sigma*omega)^2". Leading "#" lines are the
    file's comment; numbers become float arrays (empty cells NaN), other columns str arrays."""
    import csv

    with open(os.fspath(path), newline="", encoding="utf-8") as f:
        lines = [line for line in f if not line.startswith("#")]
    reader = csv.reader(lines)
    try:
        header = next(reader)
    except StopIteration:
        raise InputError(f"{os.fspath(path)}: no header row") from None
    rows = list(reader)
    names, units = [], {}
    for h in header:
        name, unit = (h[:h.index("[")], h[h.index("[") + 1:-1]) if h.endswith("]") and "[" in h else (h, "")
        names.append(name)
        units[name] = unit
    columns = {}
    for k, name in enumerate(names):
        cells = [r[k] if k < len(r) else "" for r in rows]
        try:
            columns[name] = np.array([float(c) if c != "" else np.nan for c in cells])
        except ValueError:
            columns[name] = np.array(cells)
    return Table(columns, units, {n: "" for n in names})


def run_lattice(scene, periods=None, seed=None):
    """Run the lattice model on `scene` (as `shallowbox lattice`): a Table of its observables,
    one row per period T (E_Hh, E_Hv in m_L (sigma omega)^2, delta and sigma_Hz in sigma,
    excited_fraction, mean_compaction, newly_excited). `periods`, `seed`: instead of [lattice]'s."""
    return Table(*_shallowbox.run_lattice(scene, periods, seed))


class Run(Table):
    """A run directory (simulator, gas or lattice): its observables as a Table, `scene` (the
    resolved scene.toml), `summary` (summary.json as a dict; empty while none was written),
    `directory`, and `time_unit` (what one row is)."""

    def __init__(self, directory):
        directory = os.fspath(directory)
        observables = os.path.join(directory, "observables.h5")
        if not os.path.isdir(directory):
            raise InputError(f"{directory}: no such run directory")
        if not os.path.isfile(observables):
            raise InputError(f"{directory}: no observables.h5 (not a run directory, or no period finished yet)")
        super().__init__(*_shallowbox._read_table(observables))
        self.directory = directory
        self.scene = Scene.load(os.path.join(directory, "scene.toml"))
        summary = os.path.join(directory, "summary.json")
        self.summary = {}
        if os.path.isfile(summary):
            with open(summary, encoding="utf-8") as f:
                self.summary = json.load(f)

    def __repr__(self):
        return f"<shallowbox.Run {self.directory}: {len(self)} rows>"


def simulate(scene, out, periods=None, progress=None, progress_every=1.0, force=False, initial=None):
    """Simulate `scene` into the run directory `out` (created; empty or absent), as
    `shallowbox simulate SCENE --out OUT` does: the same files, bit for bit. `initial`: start from
    that snapshot file instead of the seed's mixture (as `--initial`). `periods` instead of
    [simulation] periods; progress(periods_done, periods_total, events_per_second) is called
    about every `progress_every` seconds. Ctrl-C stops the run cleanly at the end of a period (a
    checkpoint there; resume() continues it) and then raises KeyboardInterrupt. Scenes that
    would not finish (plates that cannot lift a grain, gap < 0.01 sigma, > 10^4 g) raise
    InputError unless `force`. The GIL is released while the run goes. Returns the Run."""
    _shallowbox._simulate(scene, os.fspath(out), periods, False, force, progress, progress_every,
                          os.fspath(initial) if initial is not None else "")
    return open_run(out)


def resume(out, periods=None, progress=None, progress_every=1.0):
    """Continue the run in `out` from its checkpoint to `periods` in total (as `shallowbox
    simulate --resume OUT --periods N`); otherwise as simulate(). Returns the Run."""
    _shallowbox._simulate(Scene.load(os.path.join(os.fspath(out), "scene.toml")), os.fspath(out), periods, True,
                          True, progress, progress_every, "")
    return open_run(out)


def open_run(directory):
    """The run in `directory` (written by shallowbox simulate or lattice): see Run."""
    return Run(directory)
