#!/usr/bin/python3
"""Prints the cell rows of DIR/sweep.csv (written by `shallowbox sweep`) as a Markdown table:
the axis values, then mean over seeds (and spread, where the sweep has several seeds) of the
burst statistics that decide a regime.  Only formats; every number comes from sweep.csv.
    sweep_table.py DIR [COLUMN ...]      (default columns below)"""
import csv
import json
import math
import sys

d = sys.argv[1]
meta = json.load(open(f"{d}/sweep.json"))
axes = [a["key"] for a in meta["axes"]]
columns = sys.argv[2:] or ["bursts", "mean_period", "cv", "psd_delta_peak_period", "psd_delta_significant",
                           "E_Hv_between_over_fixed_point", "sigma_Hz_jump", "xcorr_r", "E_Lh_over_E_Hh_before",
                           "cluster_area_fraction_between", "light_inside_between", "recompaction_time",
                           "wait_after_recompaction"]
rows = list(csv.DictReader(open(f"{d}/sweep.csv")))
header = rows and list(rows[0].keys())


def field(name):
    """The CSV column of a statistic: its name, or its name with [units]."""
    for h in header:
        if h == name or h.startswith(name + "["):
            return h
    raise SystemExit(f"{d}/sweep.csv: no column {name}")


def short(key):
    return key.replace("species.", "").replace("tangential_restitution", "beta0").replace("box.", "")


def fmt(x, digits=3):
    try:
        v = float(x)
    except ValueError:
        return "–"
    if math.isnan(v):
        return "–"
    return f"{v:.{digits}g}"


cells = [r for r in rows if r["kind"] == "cell"]
names = [field(c) for c in columns]
print("| " + " | ".join([short(a) for a in axes] + names) + " |")
print("|" + "---|" * (len(axes) + len(names)))
for r in cells:
    vals = [fmt(r[a], 6) for a in axes]  # an axis value as given (1.745, not 1.75)
    for n in names:
        v = fmt(r[n])
        sd = r.get(n.split("[")[0] + "_sd" + (n[n.index("["):] if "[" in n else ""), "")
        if sd not in ("", None) and fmt(sd) != "–" and int(r.get("seeds", "1") or 1) > 1:
            v += f" ± {fmt(sd)}"
        vals.append(v)
    print("| " + " | ".join(vals) + " |")
