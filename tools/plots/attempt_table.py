#!/usr/bin/python3
"""Chain-reaction attempts and their growth (issue 16, docs/VALIDATION.md, "Attempts that
fizzle") of runs already analysed by `shallowbox analyze` (a run's or an ensemble's
analysis.json: attempt_rate, attempt_growth, attempts_by_area_fraction): one Markdown row per
run, the attempts per 10^3 T, the share that grew into bursts, and that share by the gathered
cluster's area fraction with the attempts counted there in brackets ('-' where fewer than
MIN_ATTEMPTS started there).  NAME=RUN1,RUN2,... pools runs (the seeds of a sweep cell) by adding
their counts.  Only adds, divides and formats.
    attempt_table.py [--min-attempts 5] NAME=RUN_DIR[,RUN_DIR...] ..."""
import json
import sys

args = sys.argv[1:]
min_attempts = 5
if args[:1] == ["--min-attempts"]:
    min_attempts, args = int(args[1]), args[2:]
header = False
for arg in args:
    name, runs = arg.split("=", 1)
    attempts = grown = periods = 0
    bins = None
    for run in runs.split(","):
        a = json.load(open(f"{run}/analysis.json"))
        if a.get("attempts") is None:
            continue
        attempts, grown = attempts + a["attempts"], grown + a["grown_attempts"]
        periods += sum(r["periods"] for r in a["runs"]) if a.get("ensemble") else a["periods"]
        run_bins = a.get("attempts_by_area_fraction") or []
        if bins is None:
            bins = [dict(b) for b in run_bins]
        else:
            for b, r in zip(bins, run_bins):
                b["attempts"] += r["attempts"]
                b["grown"] += r["grown"]
    bins = bins or []
    if not header:
        print("| run | attempts per 10³ T | grown | " +
              " | ".join(f"grown, {b['area_fraction'][0]:g}–{b['area_fraction'][1]:g}" for b in bins) + " |")
        print("|---" * (len(bins) + 3) + "|")
        header = True
    cells = [f"{b['grown'] / b['attempts']:.2f} ({b['attempts']})" if b["attempts"] >= min_attempts else "–" for b in bins]
    print(f"| {name} | {f'{1e3 * attempts / periods:.2g}' if periods else '–'} | "
          f"{f'{grown / attempts:.2f}' if attempts else '–'} | " + " | ".join(cells) + " |")
