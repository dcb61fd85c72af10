#!/usr/bin/python3
"""The shape of the quiet stretches between bursts, simulator against lattice, scene by scene
(docs/VALIDATION.md, "The shape of the waits"): from each pair SIM_RUN=LATTICE_RUN's
analysis.json (`shallowbox analyze`, its quiet_stretches and burst_list), one CSV row per pair on
standard output; with --plot PNG, the two tiers' distributions of the quiet stretches for four
pairs (--show NAME,NAME,...: the simulator runs' names; default the first four) and, for every
pair, the two tiers' serial correlations (regular scenes, simulator CV < 1, apart from the
others).  On standard error, across the pairs: how each tier's CV goes with its burst-size CV
(Pearson and Spearman; all, regular, regular but m_H 4), the range of the simulator's
expansion_slope over the regular scenes, and with --probe TABLE (docs/validation/
cluster_probe_expansion.csv; the pairs' names its cases through tools/validation_scenes.txt) how
the probe's relative expansion spread (expansion_sd / expansion) goes with the simulator's
burst-size CV.  Reads the toolkit's outputs only.

    wait_table.py [--plot PNG [--show NAME,...]] [--probe TABLE] SIM_RUN=LATTICE_RUN...
"""
import csv
import json
import math
import os
import sys

COLUMNS = ["bursts", "cv", "quiet_median[T]", "quiet_q05[T]", "quiet_q95[T]", "quiet_skewness", "serial_r", "serial_r_se",
           "expansion_sd", "expansion_r", "burst_duration[T]", "burst_size_cv", "expansion_size_r", "expansion_slope[T]"]


def record(run):
    path = os.path.join(run, "analysis.json")
    if not os.path.isfile(path):
        sys.exit("wait_table.py: %s missing: run `shallowbox analyze %s` first" % (path, run))
    a = json.load(open(path))
    q = a.get("quiet_stretches")
    if q is None:
        sys.exit("wait_table.py: %s/analysis.json has no quiet_stretches: analyse it again with this shallowbox" % run)
    bursts = sum(r["bursts"] for r in a["runs"]) if a.get("ensemble") else a.get("bursts")
    return a, [bursts, a.get("cv"), q["quantiles"]["q50"], q["quantiles"]["q05"], q["quantiles"]["q95"],
               q["skewness"], q["serial_correlation"], q["serial_correlation_se"], q["expansion_sd"],
               q["expansion_correlation"], q["burst_duration_mean"], q["burst_size_cv"], q["expansion_size_correlation"],
               q["expansion_slope"]]


def stretches(a):
    """The quiet stretches of a run's (or, for an ensemble, each of its runs') burst list."""
    if a.get("ensemble"):
        out = []
        for r in a["runs"]:
            out += stretches(json.load(open(os.path.join(r["run"], "analysis.json"))))
        return out
    b = a.get("burst_list", [])
    return [y["start"] - x["end"] for x, y in zip(b, b[1:])]


def ranks(v):
    order = sorted(range(len(v)), key=lambda k: v[k])
    r = [0.0] * len(v)
    for i, k in enumerate(order):
        r[k] = float(i)
    return r


def pearson(x, y):
    n = len(x)
    mx, my = sum(x) / n, sum(y) / n
    sxy = sum((a - mx) * (b - my) for a, b in zip(x, y))
    return sxy / math.sqrt(sum((a - mx) ** 2 for a in x) * sum((b - my) ** 2 for b in y))


def summary(rows, probe):
    """Across the pairs, on standard error (docs/VALIDATION.md, "The shape of the waits")."""
    CV, SIZE, SLOPE = 1, 11, 13
    def line(label, pick, tier):
        x = [r[tier][SIZE] for r in pick]
        y = [r[tier][CV] for r in pick]
        print("%s %s (%d): CV against burst-size CV: Pearson %.2f, Spearman %.2f" %
              ("simulator" if tier == 3 else "lattice", label, len(pick), pearson(x, y), pearson(ranks(x), ranks(y))),
              file=sys.stderr)
    both = [r for r in rows if r[3][CV] is not None and r[3][SIZE] is not None and r[4][SIZE] is not None]
    regular = [r for r in both if r[3][CV] < 1]
    groups = (("all", both), ("regular", regular), ("regular but held_062_mass4", [r for r in regular if r[0] != "held_062_mass4"]))
    for tier in (3, 4):
        for label, pick in groups:
            line(label, pick, tier)
    slopes = [r[3][SLOPE] for r in regular if r[3][SLOPE] is not None]
    print("simulator regular (%d): the stretch's slope on the expansion %.0f to %.0f T per unit of ln area" %
          (len(slopes), min(slopes), max(slopes)), file=sys.stderr)
    if probe:
        table = {r["case"]: r for r in csv.DictReader(open(probe))}
        case = {l.split("|")[0]: l.split("|")[1] for l in open("tools/validation_scenes.txt") if not l.startswith("#")}
        for label, pick in (("all", both), ("regular", regular)):
            xs, ys = [], []
            for r in pick:
                p = table.get(case.get(r[0], ""), {})
                if p.get("expansion_sd") and p.get("expansion") and case[r[0]] == r[0]:  # runs with their own probe case
                    xs.append(float(p["expansion_sd"]) / float(p["expansion"]))
                    ys.append(r[3][SIZE])
            print("probe %s (%d): relative expansion spread against the simulator's burst-size CV: Pearson %.2f, "
                  "Spearman %.2f" % (label, len(xs), pearson(xs, ys), pearson(ranks(xs), ranks(ys))), file=sys.stderr)


def fmt(x):
    return "" if x is None else ("%.4g" % x if isinstance(x, float) else str(x))


def main(argv):
    plot, show, probe = None, None, None
    if len(argv) >= 2 and argv[0] == "--plot":
        plot, argv = argv[1], argv[2:]
        if len(argv) >= 2 and argv[0] == "--show":
            show, argv = argv[1].split(","), argv[2:]
    if len(argv) >= 2 and argv[0] == "--probe":
        probe, argv = argv[1], argv[2:]
    if not argv or any("=" not in p for p in argv):
        sys.exit(__doc__)
    print("run," + ",".join("sim_" + c for c in COLUMNS) + "," + ",".join("lattice_" + c for c in COLUMNS))
    rows = []
    for pair in argv:
        sim, lat = pair.split("=", 1)
        (sa, s), (la, l) = record(sim), record(lat)
        rows.append((os.path.basename(sim.rstrip("/")), sa, la, s, l))
        print(",".join([rows[-1][0]] + [fmt(x) for x in s] + [fmt(x) for x in l]))
    if len(rows) >= 4:
        summary(rows, probe)
    if plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        shown = rows[:4] if show is None else [r for n in show for r in rows if r[0] == n]
        if show is not None and len(shown) != len(show):
            sys.exit("wait_table.py: --show %s: not all of them are among the pairs" % ",".join(show))
        fig, ax = plt.subplots(1, len(shown) + 1, figsize=(3.4 * (len(shown) + 1), 3.4))
        for k, (name, sa, la, _, _) in enumerate(shown):
            qs, ql = stretches(sa), stretches(la)
            top = sorted(qs + ql)[int(0.995 * (len(qs) + len(ql) - 1))]  # the rare longest left out of the range
            bins = [top * i / 40 for i in range(41)]
            ax[k].hist(qs, bins=bins, density=True, alpha=0.55, label="simulator (%d)" % len(qs))
            ax[k].hist(ql, bins=bins, density=True, alpha=0.55, label="lattice (%d)" % len(ql))
            ax[k].set_title(name, fontsize=9)
            ax[k].set_xlabel("quiet stretch [T]")
            ax[k].legend(fontsize=7)
        ax[0].set_ylabel("density [1/T]")
        last = ax[len(shown)]
        both = [r for r in rows if r[3][6] is not None and r[4][6] is not None]
        for regular, marker, label in ((True, "o", "regular (sim. CV < 1)"), (False, "x", "frozen")):
            pick = [r for r in both if (r[3][1] is not None and r[3][1] < 1) == regular]
            last.plot([r[3][6] for r in pick], [r[4][6] for r in pick], marker, ls="none", label=label)
        last.plot([-0.5, 1], [-0.5, 1], "k:", lw=0.8)
        last.axhline(0, color="0.7", lw=0.6)
        last.axvline(0, color="0.7", lw=0.6)
        last.set_xlabel("simulator: r(stretch k, k+1)")
        last.set_ylabel("lattice: r(stretch k, k+1)")
        last.set_title("successive stretches, every scene", fontsize=9)
        last.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(plot, dpi=110)


if __name__ == "__main__":
    main(sys.argv[1:])
