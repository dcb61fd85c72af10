#!/usr/bin/python3
"""Chain-reaction attempts and their growth (issue 16, docs/VALIDATION.md, "Attempts that
fizzle") of runs already analysed by `shallowbox analyze` (a run's or an ensemble's
analysis.json: attempts, grown_attempts, attempts_by_area_fraction): one Markdown row per run,
the attempts per 10^3 T, the share that grew into bursts, and that share by the gathered
cluster's area fraction with the attempts counted there in brackets ('-' where fewer than
MIN_ATTEMPTS started there).  NAME=RUN1,RUN2,... pools runs (the seeds of a sweep cell) by adding
their counts.  --plot FILE.png also draws the growth against the area fraction (binomial error
bars), one line per run, and --lattice G a dashed line at the lattice's growth G.  --by
light_inside splits by the light grains trapped in the cluster instead (attempts_by_light_inside:
those that started from a loose cluster, area fraction 0.45-0.65), light_inside_settled by the
same, for those 300-600 T after a burst's end (attempts_by_light_inside_settled), after_burst by
the time since the last burst's end (attempts_after_burst; lattice runs have it too).  Only adds,
divides, formats and draws.
    attempt_table.py [--min-attempts 5] [--by area_fraction|light_inside|light_inside_settled|after_burst]
                     [--plot FILE.png [--lattice G]]
                     NAME=RUN_DIR[,RUN_DIR...] ..."""
import json
import sys

# --by: the analysis.json field, and the key of each bin's [lo, hi)
FIELDS = {"area_fraction": ("attempts_by_area_fraction", "area_fraction"),
          "light_inside": ("attempts_by_light_inside", "light_inside"),
          "light_inside_settled": ("attempts_by_light_inside_settled", "light_inside"),
          "after_burst": ("attempts_after_burst", "time_since_burst")}


def pooled(runs, by):
    """Summed attempts, grown attempts, periods and per-bin counts of the runs' analysis.json."""
    attempts = grown = periods = 0
    bins = None
    for run in runs.split(","):
        a = json.load(open(f"{run}/analysis.json"))
        if a.get("attempts") is None:
            continue
        attempts, grown = attempts + a["attempts"], grown + a["grown_attempts"]
        periods += sum(r["periods"] for r in a["runs"]) if a.get("ensemble") else a["periods"]
        run_bins = a.get(FIELDS[by][0]) or []
        if bins is None:
            bins = [dict(b) for b in run_bins]
        else:
            for b, r in zip(bins, run_bins):
                b["attempts"] += r["attempts"]
                b["grown"] += r["grown"]
    return attempts, grown, periods, bins or []


args = sys.argv[1:]
min_attempts, plot, lattice, by = 5, None, None, "area_fraction"
while args and args[0].startswith("--"):
    if args[0] == "--min-attempts":
        min_attempts = int(args[1])
    elif args[0] == "--plot":
        plot = args[1]
    elif args[0] == "--lattice":
        lattice = float(args[1])
    elif args[0] == "--by" and args[1] in FIELDS:
        by = args[1]
    else:
        sys.exit(f"attempt_table.py: unknown option {args[0]}")
    args = args[2:]
header = False
curves = []


key = FIELDS[by][1]


def edge(b, k):
    v = b[key][k]
    return "" if v is None else f"{v:g}"


for arg in args:
    name, runs = arg.split("=", 1)
    attempts, grown, periods, bins = pooled(runs, by)
    if not header:
        print("| run | attempts per 10³ T | grown | " +
              " | ".join(f"grown, {edge(b, 0)}–{edge(b, 1)}" for b in bins) + " |")
        print("|---" * (len(bins) + 3) + "|")
        header = True
    cells = [f"{b['grown'] / b['attempts']:.2f} ({b['attempts']})" if b["attempts"] >= min_attempts else "–" for b in bins]
    print(f"| {name} | {f'{1e3 * attempts / periods:.2g}' if periods else '–'} | "
          f"{f'{grown / attempts:.2f}' if attempts else '–'} | " + " | ".join(cells) + " |")
    curves.append((name, [b for b in bins if b["attempts"] >= min_attempts]))
if plot:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for name, bins in curves:
        if not bins:
            continue
        # Bin centres; the open top bin drawn a half bin beyond its lower edge, the bottom one
        # a half bin below its upper edge.
        def centre(b):
            lo, hi = b[key]
            half = {"light_inside": 2.5, "area_fraction": 0.05, "time_since_burst": 50}[key]
            if hi is None and key == "time_since_burst":
                return 1.4 * lo  # drawn on a log axis
            if hi is None or (key == "area_fraction" and hi >= 1):
                return lo + (1.2 if key == "area_fraction" else 1) * half
            if lo == 0:
                return hi - half
            return 0.5 * (lo + hi)
        x = [centre(b) for b in bins]
        g = [b["grown"] / b["attempts"] for b in bins]
        e = [(gi * (1 - gi) / b["attempts"]) ** 0.5 for gi, b in zip(g, bins)]
        ax.errorbar(x, g, yerr=e, marker="o", capsize=3, label=name)
    if lattice is not None:
        ax.axhline(lattice, color="k", ls="--", lw=1, label=f"lattice, every scene (~{lattice:g})")
    ax.set_xlabel({"area_fraction": "area fraction of the gathered heavy cluster before the attempt",
                   "light_inside": "light grains trapped in the loose gathered cluster before the attempt",
                   "light_inside_settled": "light grains trapped in the gathered cluster, 300-600 T after a burst",
                   "after_burst": "time since the last burst's end [T]"}[by])
    ax.set_ylabel("share of chain-reaction attempts that grew into a burst")
    ax.set_yscale("log")
    if key == "time_since_burst":
        ax.set_xscale("log")
    ax.set_ylim(3e-3, 1.5)
    ax.legend(fontsize=8, loc="best")
    ax.set_title("Attempts that fizzle (shallowbox analyze)")
    fig.tight_layout()
    fig.savefig(plot, dpi=120)
    print(f"written: {plot}")
