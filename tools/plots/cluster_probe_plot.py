#!/usr/bin/python3
"""The cluster probe against the full simulator's readiness (issue 16, docs/VALIDATION.md, "The
cluster probe"), from the CSVs of tools/cluster_probe.sh: left, the share of probe trials that
burst (stage matched: each validation run's scene with its measured trapped light grains)
against that run's readiness (the share of its chain-reaction attempts 400-600 T after a burst
that grew, the CSV's sim_* columns), binomial error bars both ways; right, the probe's share
over the lid x amplitude grid (stage scenes) at 5, 15 and 25 trapped grains.  Only reads and
draws.
    cluster_probe_plot.py MATCHED.csv SCENES.csv OUT.png"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

if len(sys.argv) != 4:
    print(__doc__, file=sys.stderr)
    sys.exit(2)
matched, scenes, out = sys.argv[1:4]
rows = list(csv.DictReader(open(matched)))
grid = [r for r in csv.DictReader(open(scenes)) if r["case"] == "lid_amplitude"]
fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.6))
for r in rows:
    if not r["sim_attempts_400_600"]:
        continue
    n, g = int(r["sim_attempts_400_600"]), float(r["sim_readiness"])
    se = (max(g * (1 - g), 1 / n) / n) ** 0.5
    restitution = r["species.heavy.restitution"] != "0.94"
    a.errorbar(g, float(r["burst_share"]), xerr=se, yerr=float(r["burst_share_error"]), marker="s" if restitution else "o",
               color="tab:red" if restitution else "tab:blue", capsize=2, ms=5, lw=1)
    a.annotate(r["case"].replace("held_062_", "").replace("held_", "A0.").replace("_10seeds", ""), (g, float(r["burst_share"])),
               fontsize=7, xytext=(3, 3), textcoords="offset points")
a.plot([0, 1], [0, 1], "k--", lw=1)
a.set_xlim(0, 1.02)
a.set_ylim(0, 1.02)
a.set_xlabel("full simulator: attempts grown 400-600 T after a burst")
a.set_ylabel("probe: share of trials that burst within 300 T")
a.set_title("Each run's scene, its own trapped light grains\n(red squares: heavy restitution 0.92, 0.96)")
for trapped, style in (("5", ":"), ("15", "-"), ("25", "--")):
    for amplitude, colour in (("0.055", "tab:green"), ("0.062", "tab:blue"), ("0.07", "tab:purple")):
        pts = sorted((float(r["box.height[sigma]"]), float(r["burst_share"]), float(r["burst_share_error"]))
                     for r in grid if r["trapped_light"] == trapped and r["drive.amplitude[sigma]"] == amplitude)
        if pts:
            b.errorbar([p[0] for p in pts], [p[1] for p in pts], yerr=[p[2] for p in pts], ls=style, color=colour, marker="o",
                       ms=4, capsize=2, label=f"A/σ {amplitude}, {trapped} trapped")
b.set_xlabel("lid height L_z [σ]")
b.set_ylabel("probe: share of trials that burst within 300 T")
b.set_title("Lid x amplitude, 5 / 15 / 25 trapped light grains")
b.legend(fontsize=7, ncol=3, loc="upper left")
b.set_ylim(0, 1.3)  # room for the legend above the lines
fig.tight_layout()
part = f"{out}.part{os.getpid()}.png"
fig.savefig(part, dpi=120)
os.replace(part, out)
print(f"written: {out}")
