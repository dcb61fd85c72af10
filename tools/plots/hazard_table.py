#!/usr/bin/python3
"""The trigger hazard of the gathered cluster (issue 16, docs/VALIDATION.md) of runs already
analysed by `shallowbox analyze` (a run's or an ensemble's analysis.json, `trigger_hazard`): one
Markdown row per run, the bursts per 10^3 T spent in each bin of the cluster's area fraction,
with the bursts counted there in brackets ('-' where the cluster spent under MIN_PERIODS there).
Only divides and formats.
    hazard_table.py [--min-periods 300] NAME=RUN_DIR ..."""
import json
import sys

args = sys.argv[1:]
min_periods = 300
if args[:1] == ["--min-periods"]:
    min_periods, args = int(args[1]), args[2:]
rows = []
for arg in args:
    name, run = arg.split("=", 1)
    bins = json.load(open(f"{run}/analysis.json"))["trigger_hazard"]
    if not rows:
        print("| run | " + " | ".join(f"{b['area_fraction'][0]:g}–{b['area_fraction'][1]:g}" for b in bins) + " |")
        print("|---" * (len(bins) + 1) + "|")
    cells = [f"{1e3 * b['bursts'] / b['periods']:.2g} ({b['bursts']})" if b["periods"] >= min_periods else "–" for b in bins]
    rows.append(name)
    print(f"| {name} | " + " | ".join(cells) + " |")
