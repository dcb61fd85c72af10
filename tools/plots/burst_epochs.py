#!/usr/bin/python3
"""What a run's observables do after a burst ends (issue 16, docs/VALIDATION.md): for each lag
(periods after a burst's end), the median over the bursts whose next burst is still to come of
E_Lh, E_Lv, delta, the heavy cluster's size, area fraction and the light grains inside it, as
a Markdown table; then the same LAGS periods before a burst starts.  Reads the run's
observables.h5 and the bursts of its analysis.json (run `shallowbox analyze RUN` first); only
takes medians and formats.
    burst_epochs.py RUN [LAG,LAG,...]"""
import json
import sys

import h5py
import numpy as np

run = sys.argv[1]
lags = [int(x) for x in sys.argv[2].split(",")] if len(sys.argv) > 2 else [0, 20, 50, 100, 200, 300, 400, 600, 1000]
bursts = json.load(open(f"{run}/analysis.json"))["burst_list"]
h5 = h5py.File(f"{run}/observables.h5", "r")
columns = ["E_Lh", "E_Lv", "delta", "cluster_size", "cluster_area_fraction", "cluster_light_inside"]
have = [c for c in columns if c in h5]
series = {c: np.asarray(h5[c][:]) for c in have}
starts = [b["start"] for b in bursts]
ends = [b["end"] for b in bursts]
units = {"E_Lh": "m_L(σω)²", "E_Lv": "m_L(σω)²", "delta": "σ", "cluster_size": "grains",
         "cluster_area_fraction": "", "cluster_light_inside": "grains"}
print(f"{run}: {len(bursts)} bursts")
for title, when in (("after a burst's end", lambda i, lag: ends[i] + lag if ends[i] + lag < starts[i + 1] else None),
                    ("before a burst's start", lambda i, lag: starts[i + 1] - lag if starts[i + 1] - lag > ends[i] else None)):
    print(f"\n| lag [T] {title} | bursts | " + " | ".join(f"{c} [{units[c]}]" if units[c] else c for c in have) + " |")
    print("|---" * (len(have) + 2) + "|")
    for lag in lags:
        picked = [t for t in (when(i, lag) for i in range(len(bursts) - 1)) if t is not None]
        if not picked:
            continue
        med = [np.median(series[c][picked]) for c in have]
        print(f"| {lag} | {len(picked)} | " + " | ".join(f"{m:.3g}" for m in med) + " |")
