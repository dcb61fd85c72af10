#!/usr/bin/python3
"""The frozen spells of a sweep's runs, as a Markdown table (issue 16, docs/VALIDATION.md): a
spell is a gap between successive bursts (peak to next start) longer than LONG periods
(default 1500 T, three times the regime's burst period of about 490 T).  Per cell, over its
seeds: the analysed time, the bursts, the spells, the share of the time spent in spells, the
rate at which spells start per period of bursting time (the time outside spells), and the spells'
mean length and CV (an exponential distribution of lengths has CV 1).  Reads every run's
analysis.json (`shallowbox sweep` writes them); only counts and formats.
    spell_table.py SWEEP_DIR [LONG]"""
import glob
import json
import math
import os
import sys

d = sys.argv[1]
long_gap = float(sys.argv[2]) if len(sys.argv) > 2 else 1500.0
meta = json.load(open(f"{d}/sweep.json"))
keys = [a["key"] for a in meta["axes"]]
values = [a["values"] for a in meta["axes"]]


def cell_value(index):
    """The axis values of cell `index` (row-major over the axes)."""
    out, rest = [], index
    for v in reversed(values):
        out.append(v[rest % len(v)])
        rest //= len(v)
    return list(reversed(out))


print("| " + " | ".join(keys) + " | seeds | analysed [T] | bursts | spells | time in spells | "
      "spell starts per 10⁴ T bursting | mean spell [T] | CV of spells |")
print("|" + "---|" * (len(keys) + 8))
for cell_dir in sorted(glob.glob(f"{d}/cell_*")):
    index = int(os.path.basename(cell_dir).split("_")[1])
    analysed = bursts = 0
    spells = []
    seeds = 0
    for run in sorted(glob.glob(f"{cell_dir}/seed_*")):
        path = f"{run}/analysis.json"
        if not os.path.exists(path):
            continue
        a = json.load(open(path))
        seeds += 1
        analysed += a["periods"]
        b = a["burst_list"]
        bursts += len(b)
        spells += [n["start"] - p["peak"] for p, n in zip(b, b[1:]) if n["start"] - p["peak"] > long_gap]
    if not seeds:
        continue
    frozen = sum(spells)
    bursting = analysed - frozen
    mean = frozen / len(spells) if spells else math.nan
    sd = math.sqrt(sum((s - mean) ** 2 for s in spells) / (len(spells) - 1)) if len(spells) > 1 else math.nan
    cells = [f"{v:g}" for v in cell_value(index)]
    shown = lambda x, f: "–" if math.isnan(x) else format(x, f)  # noqa: E731
    print("| " + " | ".join(cells) + f" | {seeds} | {analysed} | {bursts} | {len(spells)} | {frozen / analysed:.0%} | "
          f"{1e4 * len(spells) / bursting:.2f} | {shown(mean, '.0f')} | {shown(sd / mean if spells else math.nan, '.2f')} |")
