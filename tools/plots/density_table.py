#!/usr/bin/python3
"""The lattice's cluster against the simulator's after a burst (docs/VALIDATION.md, "The lattice's
density after a burst"): for pairs of run directories SIM=LATTICE, each with analysis.json from
`shallowbox analyze` (a lattice run writes the simulator's cluster columns, so both have
cluster_after_burst and attempts_after_burst), one row per bin of the time since the last burst's
end: both runs' cluster area fraction (the dilated convex hull's, the same formula in both
tiers) and their chain-reaction attempts with the share that grew into a burst.

  tools/plots/density_table.py [--plot OUT.png] SIM_RUN=LATTICE_RUN ...

Prints a Markdown table (blank: no periods or no attempts in that bin).  With --plot, also a
figure: area fraction and growth against the time since a burst, one colour per pair, the
simulator solid and the lattice dashed, binomial error bars on the growth.  Only reads and draws.
"""
import argparse
import json
import math
import os
import sys


def load(run):
    path = os.path.join(run, "analysis.json")
    try:
        a = json.load(open(path))
    except (OSError, ValueError) as e:
        sys.exit("density_table.py: %s: %s (expected `shallowbox analyze %s` first)" % (path, e, run))
    density = {tuple(b["time_since_burst"]): b["area_fraction"] for b in a.get("cluster_after_burst", [])}
    attempts = {tuple(b["time_since_burst"]): (b["attempts"], b["grown"]) for b in a.get("attempts_after_burst", [])}
    if not density:
        sys.exit("density_table.py: %s has no cluster_after_burst (a run without cluster columns)" % path)
    return density, attempts


def label(edges):
    lo, hi = edges
    return "%g–%s" % (lo, "" if hi is None else "%g" % hi)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--plot", metavar="OUT.png")
    ap.add_argument("pairs", nargs="+", metavar="SIM_RUN=LATTICE_RUN")
    args = ap.parse_args()
    rows = []
    for pair in args.pairs:
        if "=" not in pair:
            sys.exit("density_table.py: %r: expected SIM_RUN=LATTICE_RUN" % pair)
        sim, lat = pair.split("=", 1)
        rows.append((os.path.basename(os.path.normpath(sim)), load(sim), load(lat)))
    num = lambda v, f="%.3f": "" if v is None else f % v
    grow = lambda a: "" if not a or not a[0] else "%.3f (%d)" % (a[1] / a[0], a[0])
    print("| run | since burst [T] | area fraction: simulator | lattice | growth (attempts): simulator | lattice |")
    print("|---|---|---|---|---|---|")
    for name, (sd, sa), (ld, la) in rows:
        for k, edges in enumerate(sd):
            if sd[edges] is None and ld.get(edges) is None:
                continue
            print("| %s | %s | %s | %s | %s | %s |" % (name if k == 0 else "", label(edges), num(sd[edges]), num(ld.get(edges)),
                                                     grow(sa.get(edges)), grow(la.get(edges))))
    if not args.plot:
        return
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 7), sharex=True)
    for i, (name, (sd, sa), (ld, la)) in enumerate(rows):
        colour = "C%d" % i
        for d, a, style, tier in ((sd, sa, "-", "simulator"), (ld, la, "--", "lattice")):
            mids = lambda keys: [0.5 * (e[0] + (e[1] if e[1] is not None else 2 * e[0])) for e in keys]
            keys = [e for e in d if d[e] is not None]
            top.plot(mids(keys), [d[e] for e in keys], style, color=colour, marker="o", ms=3, label="%s, %s" % (name, tier))
            keys = [e for e in a if a[e][0] >= 5]
            g = [a[e][1] / a[e][0] for e in keys]
            err = [math.sqrt(max(p * (1 - p), 1e-4) / a[e][0]) for p, e in zip(g, keys)]
            bottom.errorbar(mids(keys), g, yerr=err, fmt=style, color=colour, marker="o", ms=3, capsize=2)
    top.set_ylabel("cluster area fraction")
    top.legend(fontsize=7)
    bottom.set_ylabel("attempts that grew into a burst")
    bottom.set_xlabel("time since the last burst's end [T]")
    bottom.set_xscale("log")
    fig.tight_layout()
    fig.savefig(args.plot, dpi=110)


if __name__ == "__main__":
    main()
