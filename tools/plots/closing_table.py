#!/usr/bin/python3
"""The closing table of docs/VALIDATION.md ("The readiness gate"): for each simulator run, by the
time since its last burst, the chain-reaction attempts and the share that grew (`analyze`:
attempts_after_burst), the light grains trapped in the cluster and its area fraction
(cluster_after_burst), and the cluster probe's burst share at that trapped count, interpolated
linearly in the probe table (docs/validation/cluster_probe_table.csv, from (0, 0); the last
share beyond it).

  tools/plots/closing_table.py [--table CSV] [--min-attempts N] RUN[=PROBE_CASE] ...
  tools/plots/closing_table.py --state RUN ...
  tools/plots/closing_table.py --plot OUT.png RUN ...

RUN is a run directory holding analysis.json; PROBE_CASE the table's `case` (default: the run
directory's name).  Prints a Markdown table; bins with fewer than --min-attempts (default 5)
attempts or before 400 T are left out.  With --state, one row per run instead: the CV of its
burst intervals, its cluster's area fraction and trapped light grains 0-100 T and 400-600 T
after a burst, and its bursts' expansion ln(delta_max^2 / delta_before^2) (`analyze`:
burst_expansion; blank where the run has none, e.g. a pooled ensemble).  With --plot, a figure
instead: each run's attempts' growth against its cluster's area fraction, one point per bin of
the time since a burst (400 T on, bins with at least --min-attempts attempts; binomial error
bars), the frozen runs (CV > 1) in red.  Only reads and draws.
"""
import argparse
import bisect
import collections
import csv
import json
import os
import sys


def share_at(points, n):
    xs = [0.0] + [p[0] for p in points]
    ys = [0.0] + [p[1] for p in points]
    if n >= xs[-1]:
        return ys[-1]
    k = bisect.bisect(xs, n)
    return ys[k - 1] + (ys[k] - ys[k - 1]) * (n - xs[k - 1]) / (xs[k] - xs[k - 1])


def load(run):
    try:
        return json.load(open(os.path.join(run, "analysis.json")))
    except (OSError, ValueError) as e:
        sys.exit("closing_table.py: %s: %s (run `shallowbox analyze %s` first)" % (run, e, run))


def state_table(runs):
    print("| run | CV | area fraction 0–100 T | 400–600 T | trapped 400–600 T | burst expansion |")
    print("|---|---|---|---|---|---|")
    fmt = lambda x, f: f % x if x else ""
    for run in runs:
        s = load(run)
        bins = {tuple(b["time_since_burst"]): b for b in s.get("cluster_after_burst") or []}
        early, late = bins.get((0.0, 100.0), {}), bins.get((400.0, 600.0), {})
        print("| %s | %s | %s | %s | %s | %s |" % (
            os.path.basename(os.path.normpath(run)), fmt(s.get("cv"), "%.2f"), fmt(early.get("area_fraction"), "%.3f"),
            fmt(late.get("area_fraction"), "%.3f"), fmt(late.get("light_inside"), "%.1f"), fmt(s.get("burst_expansion"), "%.2f")))


def growth_plot(runs, out, min_attempts):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.8))
    colours = plt.get_cmap("tab20").colors
    for k, run in enumerate(runs):
        s = load(run)
        frozen = (s.get("cv") or 0) > 1
        xs, ys, es = [], [], []
        for b, c in zip(s.get("attempts_after_burst") or [], s.get("cluster_after_burst") or []):
            if b["time_since_burst"][0] < 400 or b["attempts"] < min_attempts or not c["area_fraction"]:
                continue
            g = b["grown"] / b["attempts"]
            xs.append(c["area_fraction"]), ys.append(max(g, 1e-3))
            es.append((max(g * (1 - g), 1 / b["attempts"]) / b["attempts"]) ** 0.5)
        if not xs:
            continue
        name = os.path.basename(os.path.normpath(run)).replace("held_062_", "").replace("_10seeds", "")
        ax.errorbar(xs, ys, yerr=[[min(e, y - 1e-3) for e, y in zip(es, ys)], es], marker="s" if frozen else "o", ms=4,
                    lw=1, capsize=2, color=colours[(2 * k) % 20 if k < 10 else (2 * k + 1) % 20], label=name + (" (frozen)" if frozen else ""))
    ax.set_yscale("log")
    ax.set_xlabel("cluster area fraction, by time since the last burst (400 T on)")
    ax.set_ylabel("share of chain-reaction attempts that grew")
    ax.set_title("Attempts stop growing as the cluster closes")
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print("written:", out)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--table", default="docs/validation/cluster_probe_table.csv")
    ap.add_argument("--min-attempts", type=int, default=5)
    ap.add_argument("--state", action="store_true", help="one row per run: the cluster's state after a burst")
    ap.add_argument("--plot", metavar="OUT.png", help="a figure of growth against area fraction instead of a table")
    a = ap.parse_args()
    if a.state:
        return state_table(a.runs)
    if a.plot:
        return growth_plot(a.runs, a.plot, a.min_attempts)
    table = collections.defaultdict(list)
    try:
        for r in csv.DictReader(open(a.table)):
            table[r["case"]].append((float(r["trapped_light"]), float(r["burst_share"])))
    except (OSError, KeyError, ValueError) as e:
        sys.exit("closing_table.py: %s: %s (expected tools/cluster_probe.sh table's CSV)" % (a.table, e))
    for v in table.values():
        v.sort()
    print("| run | since burst [T] | attempts | growth | trapped | area fraction | probe G(trapped) |")
    print("|---|---|---|---|---|---|---|")
    for spec in a.runs:
        run, _, case = spec.partition("=")
        case = case or os.path.basename(os.path.normpath(run))
        if case not in table:
            sys.exit("closing_table.py: %s: no case %r in %s" % (spec, case, a.table))
        s = load(run)
        try:
            attempts, cluster = s["attempts_after_burst"], s["cluster_after_burst"]
        except KeyError as e:
            sys.exit("closing_table.py: %s: no %s in analysis.json (analyze it again with this build)" % (run, e))
        first = True
        for b, c in zip(attempts, cluster):
            lo, hi = b["time_since_burst"]
            if lo < 400 or b["attempts"] < a.min_attempts or not c["light_inside"]:
                continue
            since = "%g–%s" % (lo, "%g" % hi if hi is not None else "")
            print("| %s | %s | %d | %.3g | %.1f | %.2f | %.2f |" % (
                os.path.basename(os.path.normpath(run)) if first else "", since, b["attempts"], b["grown"] / b["attempts"],
                c["light_inside"], c["area_fraction"], share_at(table[case], c["light_inside"])))
            first = False


if __name__ == "__main__":
    main()
