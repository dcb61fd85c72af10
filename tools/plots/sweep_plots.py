#!/usr/bin/python3
"""Draws DIR/sweep.png from DIR/sweep.csv and DIR/sweep.json (written by `shallowbox sweep`):
burst rate, CV and the fraction of seeds with a significant PSD(delta) peak over the grid,
heat maps for two axes, curves with the seeds' spread for one.  Only draws; every number
comes from sweep.csv."""
import csv
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

d = sys.argv[1]
meta = json.load(open(f"{d}/sweep.json"))
axes = [a["key"] for a in meta["axes"]]
values = [a["values"] for a in meta["axes"]]
rows = [r for r in csv.DictReader(open(f"{d}/sweep.csv")) if r["kind"] == "cell"]


def num(r, key):
    for k, v in r.items():
        if k == key or k.startswith(key + "["):
            try:
                return float(v)
            except ValueError:
                return math.nan
    return math.nan


def short(key):
    """species.heavy.x -> heavy x; a linked axis species.heavy.x+species.light.x -> heavy+light x."""
    parts = [k.split(".") for k in key.split("+")]
    if len(parts) > 1 and all(p[-1] == parts[0][-1] and len(p) == 3 for p in parts):
        return "+".join(p[1] for p in parts) + " " + parts[0][-1]
    return "+".join(".".join(p[1:]) if p[0] == "species" else ".".join(p) for p in parts)


axes = [short(a) for a in axes]
panels = [("burst_rate", "burst rate [1/T]", "viridis"), ("mean_period", "mean burst interval [T]", "cividis"),
          ("cv", "CV of burst intervals", "magma_r"),
          ("psd_delta_significant", "seeds with a significant PSD($\\delta$) peak", "Greens")]
title = f"{meta['scene']}: {meta['periods']} T per run, seeds {meta['seeds'][0]}-{meta['seeds'][1]}"
if len(axes) == 2:
    fig, ax = plt.subplots(1, 4, figsize=(20, 4.6), constrained_layout=True)
    for a, (key, label, cmap) in zip(ax, panels):
        grid = np.full((len(values[0]), len(values[1])), np.nan)
        for r in rows:
            c = int(r["cell"])
            grid[c // len(values[1]), c % len(values[1])] = num(r, key)
        im = a.imshow(grid, origin="lower", aspect="auto", cmap=cmap,
                      vmin=0 if key != "burst_rate" else None, vmax=1 if key == "psd_delta_significant" else None)
        a.set_xticks(range(len(values[1])), [f"{v:g}" for v in values[1]], rotation=45)
        a.set_yticks(range(len(values[0])), [f"{v:g}" for v in values[0]])
        a.set_xlabel(axes[1])
        a.set_ylabel(axes[0])
        lo, hi = im.get_clim()
        for i in range(grid.shape[0]):
            for j in range(grid.shape[1]):
                if np.isfinite(grid[i, j]):
                    # Text in the colour that stands out against the cell's.
                    r, g, b, _ = im.cmap(im.norm(grid[i, j]))
                    a.text(j, i, f"{grid[i, j]:.2g}", ha="center", va="center", fontsize=7,
                           color="k" if 0.299 * r + 0.587 * g + 0.114 * b > 0.5 else "w")
        fig.colorbar(im, ax=a, label=label)
        a.set_title(label, fontsize=10)
else:
    fig, ax = plt.subplots(1, 4, figsize=(20, 4), constrained_layout=True)
    x = values[0]
    for a, (key, label, _) in zip(ax, panels):
        y = [num(r, key) for r in rows]
        e = [num(r, key + "_sd") for r in rows]
        a.errorbar(x, y, yerr=[0 if math.isnan(v) else v for v in e], marker="o", capsize=3)
        a.set_xlabel(axes[0])
        a.set_ylabel(label)
        a.grid(alpha=0.3)
fig.suptitle(title, fontsize=10)
fig.savefig(f"{d}/sweep.png", dpi=110)
