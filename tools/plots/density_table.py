#!/usr/bin/python3
"""The lattice's cluster against the simulator's after a burst (docs/VALIDATION.md, "The lattice's
density after a burst"): for pairs of run directories SIM=LATTICE, each with analysis.json from
`shallowbox analyze` (a lattice run writes the simulator's cluster columns, so both have
cluster_after_burst and attempts_after_burst), one row per bin of the time since the last burst's
end: both runs' cluster area fraction (the dilated convex hull's, the same formula in both
tiers) and their chain-reaction attempts with the share that grew into a burst; then a second
table from gas_after_burst: the quiet periods, both runs' attempt rate and the simulator's light
grains' horizontal energy E_Lh (the lattice has no light gas).

  tools/plots/density_table.py [--plot OUT.png] SIM_RUN=LATTICE_RUN ...

Prints a Markdown table (blank: no periods or no attempts in that bin).  With --plot, also a
figure: area fraction, growth, attempt rate and the simulator's E_Lh against the time since a
burst, one colour per pair, the simulator solid and the lattice dashed, binomial error bars on
the growth, bins of at least 100 quiet periods for the rates.  Only reads and draws.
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
    if "gas_after_burst" not in a:
        sys.exit("density_table.py: %s has no gas_after_burst (rerun `shallowbox analyze %s`)" % (path, run))
    gas = {tuple(b["time_since_burst"]): b for b in a["gas_after_burst"]}
    return density, attempts, gas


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
    for name, (sd, sa, _), (ld, la, _) in rows:
        for k, edges in enumerate(sd):
            if sd[edges] is None and ld.get(edges) is None:
                continue
            print("| %s | %s | %s | %s | %s | %s |" % (name if k == 0 else "", label(edges), num(sd[edges]), num(ld.get(edges)),
                                                     grow(sa.get(edges)), grow(la.get(edges))))
    print()
    print("| run | since burst [T] | quiet periods: simulator | lattice | attempt rate [1/T]: simulator | lattice "
          "| simulator's E_Lh [m_L (sigma omega)^2] |")
    print("|---|---|---|---|---|---|---|")
    for name, (_, _, sg), (_, _, lg) in rows:
        first = True
        for edges, b in sg.items():
            l = lg.get(edges, {"periods": 0, "attempt_rate": None})
            if not b["periods"] and not l["periods"]:
                continue
            print("| %s | %s | %d | %d | %s | %s | %s |" % (name if first else "", label(edges), b["periods"], l["periods"],
                                                            num(b["attempt_rate"], "%.2e"), num(l["attempt_rate"], "%.2e"),
                                                            num(b["E_Lh"], "%.2e")))
            first = False
    if not args.plot:
        return
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (top, bottom, rate, gas_axis) = plt.subplots(4, 1, figsize=(7, 12), sharex=True)
    mids = lambda keys: [0.5 * (e[0] + (e[1] if e[1] is not None else 2 * e[0])) for e in keys]  # noqa: E731
    light = False  # any light-grain energy drawn
    for i, (name, (sd, sa, sg), (ld, la, lg)) in enumerate(rows):
        colour = "C%d" % i
        for g, style in ((sg, "-"), (lg, "--")):
            keys = [e for e in g if g[e]["periods"] >= 100 and g[e]["attempt_rate"] is not None]
            keys = [e for e in keys if g[e]["attempt_rate"] > 0]  # a log axis
            rate.plot(mids(keys), [g[e]["attempt_rate"] for e in keys], style, color=colour, marker="o", ms=3)
        keys = [e for e in sg if sg[e]["periods"] >= 100 and sg[e]["E_Lh"] is not None and sg[e]["E_Lh"] > 0]
        light = light or bool(keys)
        gas_axis.plot(mids(keys), [sg[e]["E_Lh"] for e in keys], "-", color=colour, marker="o", ms=3)
        for d, a, style, tier in ((sd, sa, "-", "simulator"), (ld, la, "--", "lattice")):
            keys = [e for e in d if d[e] is not None]
            top.plot(mids(keys), [d[e] for e in keys], style, color=colour, marker="o", ms=3, label="%s, %s" % (name, tier))
            keys = [e for e in a if a[e][0] >= 5]
            g = [a[e][1] / a[e][0] for e in keys]
            err = [math.sqrt(max(p * (1 - p), 1e-4) / a[e][0]) for p, e in zip(g, keys)]
            bottom.errorbar(mids(keys), g, yerr=err, fmt=style, color=colour, marker="o", ms=3, capsize=2)
    top.set_ylabel("cluster area fraction")
    top.legend(fontsize=7)
    bottom.set_ylabel("attempts that grew into a burst")
    rate.set_ylabel("attempts per period [1/T]")
    rate.set_yscale("log")
    gas_axis.set_ylabel("simulator's E_Lh [m_L (sigma omega)^2]")
    if light:
        gas_axis.set_yscale("log")
    else:  # no run with light grains among the pairs
        gas_axis.text(0.5, 0.5, "no light-grain energy in these runs", transform=gas_axis.transAxes, ha="center")
    gas_axis.set_xlabel("time since the last burst's end [T]")
    gas_axis.set_xscale("log")
    fig.tight_layout()
    fig.savefig(args.plot, dpi=110)


if __name__ == "__main__":
    main()
