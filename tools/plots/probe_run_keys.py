#!/usr/bin/python3
"""Per-run values from the cluster probe (docs/calibration.md, "Per-run values"): for every run
of tools/validation_scenes.txt but the flat bottom, its probe case's COLUMN of TABLE
(docs/validation/cluster_probe_*.csv, `tools/cluster_probe.sh`) as the [lattice] KEY, optionally
mapped by --scaled-expansion (the lattice expansion 1 - exp(-L_b x / x_b) of the probe's x against
the bundled scene's x_b, tools/probe_expansion.sh).  Prints the CSV `run,KEY` that calibrate,
validate and tools/lattice_on_scenes.sh read.  Reads the toolkit's outputs only.

    probe_run_keys.py TABLE COLUMN KEY [--scaled-expansion]
"""
import csv
import math
import sys


def main(argv):
    scaled = "--scaled-expansion" in argv
    argv = [a for a in argv if a != "--scaled-expansion"]
    if len(argv) != 3:
        sys.exit(__doc__)
    table, column, key = argv
    value = {r["case"]: r[column] for r in csv.DictReader(open(table)) if r.get(column)}
    if scaled:  # the bundled fit's own expansion, ln(1/(1 - e)) of its two parts at m_H 7.8
        L_b = -math.log(1 - 0.213) + 2.75 / (1 + 7.8)
        x_b = float(value["train_062"])
        value = {c: "%.6f" % (1 - math.exp(-L_b * float(x) / x_b)) for c, x in value.items()}
    print("# %s: %s's %s by the run's probe case" % (key, table, column))
    print("run,%s" % key)
    for line in open("tools/validation_scenes.txt"):
        if line.startswith("#") or line.startswith("held_062_flat|"):
            continue
        name, case, _ = line.rstrip("\n").split("|")
        if case not in value:
            sys.exit("probe_run_keys.py: %s has no %s for %s: rerun tools/cluster_probe.sh" % (table, column, case))
        print("%s,%s" % (name, value[case]))


if __name__ == "__main__":
    main(sys.argv[1:])
