#!/usr/bin/python3
"""The figures of shallowbox: `shallowbox plot` runs this script (and `analyze` and `sweep` run it
for their own figures).  It only draws: every number comes from a file a command wrote.

    shallowbox_plots.py KIND INPUT --out BASE [--format png,svg] [--labels JSON] [--y COLUMN]
                        [--window FROM:TO]

KIND and what it draws (INPUT is what the command wrote):
  bifurcation  continue's CSV: every branch against the continued key, stable stretches solid and
               unstable ones dashed, special points marked and labelled (fold1, flip1, ...);
               --y picks the column drawn (default vertical_energy)            -> BASE.EXT
  curves       continue's FILE.curves.csv: fold/flip curves in two parameters  -> BASE.EXT
  stability    scan's CSV (a stability diagram or basins): the attractor of every cell (status,
               impact sequence and period) and its vertical energy, with colour bars     -> BASE.EXT
  regularity   lattice-scan's CSV: burst count, mean period and CV of the burst intervals over
               the grid (cells without bursts grey)                            -> BASE.EXT
  sweep        a sweep directory (sweep.csv, sweep.json): burst rate, mean interval, CV and the
               seeds with a significant PSD(delta) peak                        -> BASE.EXT
  snapshot     a snapshot of simulate (DIR/snapshots/snapshot_P.h5): the top view of `picture`,
               axes in sigma, heavy blue, light red, a legend with counts          -> BASE.EXT
  run          a run directory after `analyze` (observables.h5, analysis.json, spectrum.csv): the
               time series, bursts shaded -> BASE_timeseries.EXT, and the spectra with their
               peaks -> BASE_spectrum.EXT; with --window FROM:TO (periods) the time series of
               that stretch alone -> BASE.EXT (default DIR/window_FROM_TO.EXT)

--labels maps a column (a scene key) to its meaning in the scene key table, e.g.
{"box.height": "L_z/sigma"}; the axis then reads "box.height (L_z/σ)".  Every file is written
whole (to a temporary name, then renamed) and listed on standard output, one per line.
"""
import argparse
import csv
import json
import math
import os
import sys
from collections import OrderedDict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import BoundaryNorm, ListedColormap  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

# Publication defaults: readable fonts, SVG text kept as text (editable, searchable).
plt.rcParams.update({
    "font.size": 11, "axes.labelsize": 12, "axes.titlesize": 11, "legend.fontsize": 9,
    "xtick.labelsize": 10, "ytick.labelsize": 10, "lines.linewidth": 1.5, "svg.fonttype": "none",
    "savefig.dpi": 200, "savefig.bbox": "tight", "axes.spines.top": False, "axes.spines.right": False,
})

written = []


def fail(message):
    print(message, file=sys.stderr)
    sys.exit(3)


def save(fig, base, formats):
    for ext in formats:
        path = f"{base}.{ext}"
        part = f"{path}.part{os.getpid()}"
        fig.savefig(part, format=ext)
        os.replace(part, path)
        written.append(path)
    plt.close(fig)


UNIT_TEXT = [("sigma*omega", "σω"), ("sigma", "σ"), ("omega", "ω"), ("alpha", "α"), ("beta0", "β₀"),
             ("mu_s", "μ_s"), ("mu_d", "μ_d"), ("^2", "²"), ("*", "·")]


def pretty(text):
    for a, b in UNIT_TEXT:
        text = text.replace(a, b)
    return text


def split_column(column):
    """'vertical_energy[m_L*(sigma*omega)^2]' -> ('vertical_energy', 'm_L*(sigma*omega)^2')."""
    if column.endswith("]") and "[" in column:
        i = column.index("[")
        return column[:i], column[i + 1:-1]
    return column, ""


def label(column, labels):
    name, unit = split_column(column)
    if name in labels:
        return f"{name} ({pretty(labels[name])})"
    # A scene key (dotted) stays as it is written; other columns read as words.
    text = name if "." in name else name.replace("_", " ")
    return f"{text} [{pretty(unit)}]" if unit else text


def number(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


def read_csv(path):
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        rows = list(reader)
        return reader.fieldnames, rows


def column_named(header, name, path):
    for c in header:
        if c == name or split_column(c)[0] == name:
            return c
    fail(f"{path}: no column {name}")


def grid_edges(values):
    """Cell edges for pcolormesh from the sorted distinct centres of one axis."""
    v = np.asarray(values, float)
    if len(v) == 1:
        return np.array([v[0] - 0.5, v[0] + 0.5]) if v[0] == 0 else np.array([v[0] * 0.95, v[0] * 1.05])
    mid = (v[1:] + v[:-1]) / 2
    return np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])


def axis_scale(values):
    """A log axis for positive values spaced evenly in log (an axis KEY=FROM:TO:COUNT:log) or
    spanning more than two decades (e.g. a rate 1e-5 .. 1e-3)."""
    v = np.unique(np.asarray(values, float))
    if len(v) < 3 or v.min() <= 0:
        return "linear"
    ratios = v[1:] / v[:-1]
    geometric = np.allclose(ratios, ratios[0], rtol=1e-6) and not np.allclose(np.diff(v), v[1] - v[0], rtol=1e-6)
    return "log" if geometric or v.max() / v.min() > 100 else "linear"


def grid_of(rows, axes, column):
    """A 2-D array over the distinct values of the two axis columns (NaN where no row)."""
    xs = sorted({number(r[axes[1]]) for r in rows})
    ys = sorted({number(r[axes[0]]) for r in rows})
    g = np.full((len(ys), len(xs)), np.nan)
    ix, iy = {x: i for i, x in enumerate(xs)}, {y: i for i, y in enumerate(ys)}
    for r in rows:
        g[iy[number(r[axes[0]])], ix[number(r[axes[1]])]] = column(r)
    return xs, ys, g


def set_axis(ax, which, column, values, labels):
    (ax.set_xlabel if which == "x" else ax.set_ylabel)(label(column, labels))
    scale = axis_scale(values)
    (ax.set_xscale if which == "x" else ax.set_yscale)(scale)
    if scale == "linear":  # at most six ticks: no labels running into each other
        (ax.xaxis if which == "x" else ax.yaxis).set_major_locator(MaxNLocator(6))


# --- continue ---------------------------------------------------------------------------------
SPECIAL_MARKERS = {"fold": "o", "flip": "s", "neimark_sacker": "D", "branch_point": "^", "grazing": "X",
                   "border_collision": "v", "stick_slip": "P"}


def bifurcation(path, base, formats, labels, y_name):
    header, rows = read_csv(path)
    param = header[3]
    ycol = column_named(header, y_name or "vertical_energy", path)
    branches = OrderedDict()
    for r in rows:
        branches.setdefault(r["branch"], []).append(r)
    fig, ax = plt.subplots(figsize=(7, 4.8))
    specials = []
    for k, (b, rs) in enumerate(branches.items()):
        colour = f"C{k % 10}"
        x = [number(r[param]) for r in rs]
        y = [number(r[ycol]) for r in rs]
        stable = [r["stable"] == "1" for r in rs]
        i = 0
        while i < len(rs):
            j = i
            while j + 1 < len(rs) and stable[j + 1] == stable[i]:
                j += 1
            # Each stretch runs to the next point so that solid and dashed meet.
            ax.plot(x[i:j + 2], y[i:j + 2], color=colour, ls="-" if stable[i] else "--",
                    label=f"branch {b}: {rs[0]['sequence']}, period {rs[0]['period']}" if i == 0 else None)
            i = j + 1
        specials += [(number(r[param]), number(r[ycol]), r["special"], r.get("label", ""), colour)
                     for r in rs if r["special"]]
    kinds_seen = []
    # Points that coincide or nearly (a fold that is also a border collision, the same flip on the period-n
    # branch and its doubled one) get one annotation: "fold2, flip3".
    span_x = max(1e-300, np.ptp([p[0] for p in specials])) if specials else 1.0
    span_y = max(1e-300, np.ptp([p[1] for p in specials])) if specials else 1.0
    groups = []
    for x, y, kind, name, colour in specials:
        ax.plot([x], [y], SPECIAL_MARKERS.get(kind, "*"), color=colour, mec="k", ms=7, zorder=5)
        if kind not in kinds_seen:
            kinds_seen.append(kind)
        for g in groups:
            if abs(g[0] - x) < 0.015 * span_x and abs(g[1] - y) < 0.015 * span_y:
                g[2].append(name or kind)
                break
        else:
            groups.append((x, y, [name or kind]))
    # Neighbouring groups' labels are stacked, not drawn over each other.
    placed = []
    for x, y, names in sorted(groups, key=lambda g: (g[1], g[0])):
        near = [dy for (px, py, dy) in placed if abs(px - x) < 0.08 * span_x and abs(py - y) < 0.08 * span_y]
        dy = max(near) + 11 if near else 5
        placed.append((x, y, dy))
        ax.annotate(", ".join(names), (x, y), textcoords="offset points", xytext=(5, dy), fontsize=8,
                    arrowprops={"arrowstyle": "-", "lw": 0.5, "color": "0.5"} if dy > 5 else None)
    ax.set_xlabel(label(param, labels))
    ax.set_ylabel(label(ycol, labels))
    handles, names = ax.get_legend_handles_labels()
    handles += [Line2D([], [], color="k", ls="-"), Line2D([], [], color="k", ls="--")]
    names += ["stable", "unstable"]
    for kind in kinds_seen:
        handles.append(Line2D([], [], ls="", marker=SPECIAL_MARKERS.get(kind, "*"), color="0.6", mec="k"))
        names.append(kind.replace("_", " "))
    # Beside the axes: a diagram with many branches has no empty corner.
    ax.legend(handles, names, loc="upper left", bbox_to_anchor=(1.02, 1.0), frameon=False)
    ax.set_title(os.path.basename(path))
    save(fig, base, formats)


def curves(path, base, formats, labels):
    header, rows = read_csv(path)
    px, py = header[2], header[3]
    fig, ax = plt.subplots(figsize=(6, 4.8))
    groups = OrderedDict()
    for r in rows:
        groups.setdefault((r["curve"], r["type"]), []).append(r)
    for k, ((c, kind), rs) in enumerate(groups.items()):
        ax.plot([number(r[px]) for r in rs], [number(r[py]) for r in rs], color=f"C{k % 10}",
                label=f"{kind.replace('_', ' ')} curve {c}")
    ax.set_xlabel(label(px, labels))
    ax.set_ylabel(label(py, labels))
    ax.legend(frameon=False)
    ax.set_title(os.path.basename(path))
    save(fig, base, formats)


# --- scan -------------------------------------------------------------------------------------
def attractor(r):
    if r["status"] != "periodic":
        return r["status"]
    return f"{r['sequence']}, period {r[column_named(list(r.keys()), 'period', '')]}"


def stability(path, base, formats, labels):
    header, rows = read_csv(path)
    axes = header[:header.index("status")]
    energy = column_named(header, "vertical_energy", path)
    # The attractors by how many cells they hold; beyond nine, "other periodic".
    counts = OrderedDict()
    for r in rows:
        counts[attractor(r)] = counts.get(attractor(r), 0) + 1
    names = sorted(counts, key=lambda n: -counts[n])
    if len(names) > 10:
        names = names[:9] + ["other periodic"]
    index = {n: i for i, n in enumerate(names)}
    # Periodic attractors in colours (tab10 without its grey), the others in greys.
    colours = iter([plt.cm.tab10(i) for i in (0, 1, 2, 3, 4, 5, 6, 8, 9)] + ["k"])
    greys = {"aperiodic": "0.55", "stuck": "0.8", "escaped": "0.3"}
    cmap = ListedColormap([greys[n] if n in greys else next(colours) for n in names])
    norm = BoundaryNorm(np.arange(len(names) + 1) - 0.5, len(names))

    def category(r):
        return index.get(attractor(r), index.get("other periodic", math.nan))

    if len(axes) == 2:
        fig, (a0, a1) = plt.subplots(1, 2, figsize=(13, 4.8), constrained_layout=True)
        xs, ys, g = grid_of(rows, axes, category)
        im = a0.pcolormesh(grid_edges(xs), grid_edges(ys), g, cmap=cmap, norm=norm)
        bar = fig.colorbar(im, ax=a0, ticks=range(len(names)))
        bar.ax.set_yticklabels([f"{n} ({counts.get(n, sum(counts[m] for m in counts if m not in names))})"
                                for n in names])
        a0.set_title("attractor (cells)")
        xs, ys, e = grid_of(rows, axes, lambda r: number(r[energy]))
        im = a1.pcolormesh(grid_edges(xs), grid_edges(ys), e, cmap="viridis")
        fig.colorbar(im, ax=a1, label=label(energy, labels))
        a1.set_title("time-averaged vertical energy")
        for a in (a0, a1):
            set_axis(a, "x", axes[1], xs, labels)
            set_axis(a, "y", axes[0], ys, labels)
    else:
        fig, (a0, a1) = plt.subplots(2, 1, figsize=(7, 6), sharex=True, constrained_layout=True)
        x = np.array([number(r[axes[0]]) for r in rows])
        c = np.array([category(r) for r in rows])
        for i, n in enumerate(names):
            sel = c == i
            a0.plot(x[sel], np.full(sel.sum(), i), "|", ms=12, color=cmap(i), label=n)
            a1.plot(x[sel], [number(r[energy]) for r, s in zip(rows, sel) if s], ".", ms=4, color=cmap(i))
        a0.set_yticks(range(len(names)), names)
        a0.set_ylim(-0.7, len(names) - 0.3)
        a0.set_title("attractor")
        a1.set_ylabel(label(energy, labels))
        set_axis(a1, "x", axes[0], x, labels)
    fig.suptitle(os.path.basename(path))
    save(fig, base, formats)


# --- lattice-scan -----------------------------------------------------------------------------
def regularity(path, base, formats, labels):
    header, rows = read_csv(path)
    axes = header[:header.index("bursts")]
    period = column_named(header, "mean_period", path)
    panels = [("bursts", "bursts", "viridis"), (period, label(period, labels), "cividis"),
              ("cv", "CV of burst intervals", "magma_r")]
    if len(axes) == 2:
        fig, ax = plt.subplots(1, 3, figsize=(17, 4.6), constrained_layout=True)
        for a, (col, text, cmap) in zip(ax, panels):
            xs, ys, g = grid_of(rows, axes, lambda r: number(r[col]))
            colours = plt.get_cmap(cmap).copy()
            colours.set_bad("0.85")  # no bursts: no period, no CV
            im = a.pcolormesh(grid_edges(xs), grid_edges(ys), np.ma.masked_invalid(g), cmap=colours)
            fig.colorbar(im, ax=a, label=text)
            set_axis(a, "x", axes[1], xs, labels)
            set_axis(a, "y", axes[0], ys, labels)
            a.set_title(text + (" (grey: no bursts)" if col != "bursts" else ""))
    else:
        fig, ax = plt.subplots(1, 3, figsize=(16, 4), constrained_layout=True)
        x = [number(r[axes[0]]) for r in rows]
        for a, (col, text, _) in zip(ax, panels):
            a.plot(x, [number(r[col]) for r in rows], marker="o")
            set_axis(a, "x", axes[0], x, labels)
            a.set_ylabel(text)
            a.grid(alpha=0.3)
    fig.suptitle(os.path.basename(path))
    save(fig, base, formats)


# --- sweep ------------------------------------------------------------------------------------
def short_key(key):
    """species.heavy.x -> heavy x; a linked axis species.heavy.x+species.light.x -> heavy+light x."""
    parts = [k.split(".") for k in key.split("+")]
    if len(parts) > 1 and all(p[-1] == parts[0][-1] and len(p) == 3 for p in parts):
        return "+".join(p[1] for p in parts) + " " + parts[0][-1]
    return "+".join(".".join(p[1:]) if p[0] == "species" else ".".join(p) for p in parts)


def sweep(d, base, formats, labels):
    meta = json.load(open(f"{d}/sweep.json"))
    keys = [a["key"] for a in meta["axes"]]
    values = [a["values"] for a in meta["axes"]]
    _, rows = read_csv(f"{d}/sweep.csv")
    rows = [r for r in rows if r["kind"] == "cell"]

    def num(r, key):
        for k, v in r.items():
            if k == key or k.startswith(key + "["):
                return number(v)
        return math.nan

    names = [f"{short_key(k)} ({pretty(labels[k])})" if k in labels else short_key(k) for k in keys]
    panels = [("burst_rate", "burst rate [1/T]", "viridis"), ("mean_period", "mean burst interval [T]", "cividis"),
              ("cv", "CV of burst intervals", "magma_r"),
              ("psd_delta_significant", "seeds with a significant PSD($\\delta$) peak", "Greens")]
    title = f"{meta['scene']}: {meta['periods']} T per run, seeds {meta['seeds'][0]}-{meta['seeds'][1]}"
    if len(keys) == 2:
        fig, ax = plt.subplots(1, 4, figsize=(20, 4.6), constrained_layout=True)
        for a, (key, text, cmap) in zip(ax, panels):
            grid = np.full((len(values[0]), len(values[1])), np.nan)
            for r in rows:
                c = int(r["cell"])
                grid[c // len(values[1]), c % len(values[1])] = num(r, key)
            im = a.imshow(grid, origin="lower", aspect="auto", cmap=cmap,
                          vmin=0 if key != "burst_rate" else None, vmax=1 if key == "psd_delta_significant" else None)
            a.set_xticks(range(len(values[1])), [f"{v:g}" for v in values[1]], rotation=45)
            a.set_yticks(range(len(values[0])), [f"{v:g}" for v in values[0]])
            a.set_xlabel(names[1])
            a.set_ylabel(names[0])
            for i in range(grid.shape[0]):
                for j in range(grid.shape[1]):
                    if np.isfinite(grid[i, j]):
                        # Text in the colour that stands out against the cell's.
                        r, g, b, _ = im.cmap(im.norm(grid[i, j]))
                        a.text(j, i, f"{grid[i, j]:.2g}", ha="center", va="center", fontsize=7,
                               color="k" if 0.299 * r + 0.587 * g + 0.114 * b > 0.5 else "w")
            fig.colorbar(im, ax=a, label=text)
            a.set_title(text, fontsize=10)
    else:
        fig, ax = plt.subplots(1, 4, figsize=(20, 4), constrained_layout=True)
        x = values[0]
        for a, (key, text, _) in zip(ax, panels):
            y = [num(r, key) for r in rows]
            e = [num(r, key + "_sd") for r in rows]
            a.errorbar(x, y, yerr=[0 if math.isnan(v) else v for v in e], marker="o", capsize=3)
            a.set_xlabel(names[0])
            a.set_xscale(axis_scale(x))
            a.set_ylabel(text)
            a.grid(alpha=0.3)
    fig.suptitle(title, fontsize=10)
    save(fig, base, formats)


# --- a snapshot -------------------------------------------------------------------------------
def snapshot(path, base, formats):
    """The top view of `picture`: grains as discs of diameter sigma seen from above the lid
    (lower grains first), heavy blue, light red, others grey; axes in sigma; legend with counts."""
    import h5py
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Circle

    with h5py.File(path, "r") as h:
        pos = h["position"][:]
        species = h["species"][:]
        a = dict(h.attrs)
    text = lambda v: v.decode() if isinstance(v, bytes) else str(v)  # noqa: E731
    roles = text(a["species_roles"]).split(",")
    lx, ly = float(a["length_x"]), float(a["length_y"])
    colours = {"heavy": "#1f4fd8", "light": "#d81f1f"}
    order = np.argsort(pos[:, 2])
    fig, ax = plt.subplots(figsize=(7.2, 6.4 * ly / lx + 0.8))
    patches = [Circle((pos[i, 0], pos[i, 1]), 0.5) for i in order]
    fills = [colours.get(roles[species[i]], "#888888") for i in order]
    ax.add_collection(PatchCollection(patches, facecolor=fills, edgecolor="k", linewidth=0.3))
    periodic = text(a.get("periodic", "F F F")).split()[:2] == ["T", "T"]
    ax.add_patch(plt.Rectangle((0, 0), lx, ly, fill=False, ls="--" if periodic else "-", lw=1))
    ax.set_xlim(-0.5, lx + 0.5)
    ax.set_ylim(-0.5, ly + 0.5)
    ax.set_aspect("equal")
    ax.set_xlabel("x [σ]")
    ax.set_ylabel("y [σ]")
    handles = []
    for role, colour in list(colours.items()) + [("other", "#888888")]:
        n = sum(1 for k in species if (roles[k] if roles[k] in colours else "other") == role)
        if n:
            handles.append(Line2D([], [], ls="", marker="o", ms=9, mfc=colour, mec="k", label=f"{n} {role}"))
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    unit = text(a["time_unit"]).replace("omega", "ω").replace("sigma", "σ")
    ax.set_title(f"period {int(a['period'])} (t = {float(a['time']):.6g} {unit}), top view from above the lid\n"
                 f"{len(species)} grains of diameter σ; {'dashed edge: periodic sides' if periodic else 'solid edge: walls'}",
                 fontsize=10)
    save(fig, base, formats)


# --- a run ------------------------------------------------------------------------------------
def run(d, base, formats, window):
    import h5py

    a = json.load(open(f"{d}/analysis.json"))
    with h5py.File(f"{d}/observables.h5", "r") as h:
        n = len(h["E_Hh"])
        t0, t1 = window if window else (0, n)
        if not 0 <= t0 < t1 <= n:
            fail(f"{d}: --window {t0}:{t1}: expected 0 <= FROM < TO <= {n} (the run's periods)")
        col = {k: h[k][t0:t1] for k in h.keys()}
    t = np.arange(t0, t0 + len(col["E_Hh"]))
    E = r"[$m_L(\sigma\omega)^2$]"
    panels = [("E_Hh", None), ("E_Hv", None), ("sigma_Hz", r"$\sigma_{Hz}$ [$\sigma$]"),
              ("delta", r"$\delta$ [$\sigma$]")]
    has_cluster = "cluster_size" in col
    fig, ax = plt.subplots(len(panels) + has_cluster, 1, sharex=True, figsize=(9, 2 * (len(panels) + has_cluster) + 1))
    for axis in ax:
        for b in a.get("burst_list", []):
            if b["end"] >= t0 and b["start"] <= t1:
                axis.axvspan(max(b["start"], t0), min(b["end"], t1), color="orange", alpha=0.25, lw=0)
    ax[0].semilogy(t, np.maximum(col["E_Hh"], 1e-12), lw=0.8, label="$E_{Hh}$ (heavy)")
    if "E_Lh" in col:
        ax[0].semilogy(t, np.maximum(col["E_Lh"], 1e-12), lw=0.8, label="$E_{Lh}$ (light)", alpha=0.8)
    ax[0].set_ylabel("horizontal energy\n" + E)
    ax[0].legend(loc="lower right", frameon=False)
    ax[1].plot(t, col["E_Hv"], lw=0.8)
    if a.get("fixed_point_energy") is not None:
        ax[1].axhline(a["fixed_point_energy"], color="k", ls="--", lw=1, label="fixed point (maps tier)")
        ax[1].legend(loc="lower right", frameon=False)
    ax[1].set_ylabel("$E_{Hv}$ " + E)
    for axis, (key, text) in zip(ax[2:], panels[2:]):
        axis.plot(t, col[key], lw=0.8)
        axis.set_ylabel(text)
    if has_cluster:
        ax[-1].plot(t, col["cluster_size"], lw=0.8, label="heavy grains in the largest cluster")
        ax[-1].set_ylabel("cluster size\n[grains]")
        twin = ax[-1].twinx()
        twin.plot(t, col["cluster_area_fraction"], lw=0.8, color="C1")
        twin.set_ylabel("area fraction", color="C1")
    ax[-1].set_xlabel("t [T]")
    if len(t):
        ax[-1].set_xlim(t[0], t[-1])
    span = f", periods {t0}-{t1}" if window else ""
    ax[0].set_title(f"{os.path.basename(os.path.normpath(d))}: {a['bursts']} "
                    f"burst{'s' if a['bursts'] != 1 else ''} (shaded){span}")
    fig.tight_layout()
    if window:  # a stretch of the run: its time series alone, BASE.EXT
        save(fig, base or f"{d}/window_{t0}_{t1}", formats)
        return
    save(fig, base + "_timeseries" if base else f"{d}/timeseries", formats)

    header, rows = read_csv(f"{d}/spectrum.csv")
    f = np.array([number(r[header[0]]) for r in rows])
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    for ax, col_name, key, what, units in [(axes[0], header[2], "psd_delta_peak", r"$\delta$", r"$\sigma^2$ T"),
                                           (axes[1], header[1], "psd_peak", r"$E_{Hh}$",
                                            r"$(m_L(\sigma\omega)^2)^2$ T")]:
        power = np.array([number(r[col_name]) for r in rows])
        ax.loglog(f[1:], power[1:], lw=1)
        if a.get(key + "_period"):
            # A peak is drawn as one only when it stands out of the AR(1) surrogates (p < 0.05).
            significant = a.get(key + "_significant", False)
            ax.axvline(1 / a[key + "_period"], color="r" if significant else "0.6", ls=":",
                       label=(f"peak {a[key + '_period']:.0f} T, Q {a[key + '_q']:.2f}, p {a[key + '_p_value']:.3f}"
                              if significant else
                              f"no significant peak (highest {a[key + '_period']:.0f} T, p {a[key + '_p_value']:.2f})"))
            ax.legend(frameon=False)
        ax.set_xlabel("frequency [1/T]")
        ax.set_ylabel(f"PSD of {what} [{units}]")
    fig.tight_layout()
    save(fig, base + "_spectrum" if base else f"{d}/spectrum", formats)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("kind", choices=["bifurcation", "curves", "stability", "regularity", "sweep", "run", "snapshot"])
    p.add_argument("input")
    p.add_argument("--out", default="", help="BASE of the files written (default beside INPUT)")
    p.add_argument("--format", default="png,svg")
    p.add_argument("--labels", default="{}")
    p.add_argument("--y", default="")
    p.add_argument("--window", default="")
    o = p.parse_args()
    formats = [f for f in o.format.split(",") if f]
    labels = json.loads(o.labels)
    base = o.out or (os.path.splitext(o.input)[0] if o.kind not in ("sweep", "run") else "")
    if o.kind == "bifurcation":
        bifurcation(o.input, base, formats, labels, o.y)
    elif o.kind == "curves":
        curves(o.input, base, formats, labels)
    elif o.kind == "stability":
        stability(o.input, base, formats, labels)
    elif o.kind == "regularity":
        regularity(o.input, base, formats, labels)
    elif o.kind == "snapshot":
        snapshot(o.input, base, formats)
    elif o.kind == "sweep":
        sweep(o.input, base or f"{o.input}/sweep", formats, labels)
    else:
        window = tuple(int(v) for v in o.window.split(":")) if o.window else None
        run(o.input, base, formats, window)
    for path in written:
        print(path)


main()
