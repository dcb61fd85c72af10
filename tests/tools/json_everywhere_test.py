#!/usr/bin/env python3
"""Every command that computes prints one JSON object with --json (and nothing else on standard
output), and every CSV the commands write is one header row and its rows (no comment lines,
a unit in brackets where a column has one, as many fields in every row): the conventions of
docs/cli.md, checked across all of them on small inputs.

    json_everywhere_test.py SHALLOWBOX MODELS WORKDIR
"""
import json
import os
import shutil
import subprocess
import sys

sb, models, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
s2 = os.path.join(models, "S2_A0.062.toml")
small = ["--set", "species.light.count=60", "--set", "species.heavy.count=30"]
W = lambda name: os.path.join(work, name)  # noqa: E731

commands = [
    ["keys", "--json"],
    ["fixed-point", s2, "--species", "heavy", "--json"],
    ["continue", s2, "--species", "heavy", "--param", "box.height=1.78:1.7", "--out", W("branch.csv"), "--json"],
    ["scan", s2, "--species", "heavy", "--param", "drive.amplitude=0.03:0.09:3", "--out", W("scan.csv"), "--json"],
    ["lattice", s2, "--periods", "3000", "--out", W("lattice"), "--json"],
    ["lattice-scan", os.path.join(models, "lattice", "cluster_only.toml"), "--param", "lattice.edge_trigger=1e-4:1e-3:2",
     "--periods", "2000", "--out", W("lattice_scan.csv"), "--json"],
    ["analyze", W("lattice"), "--json", "--no-plots", "--surrogates", "5"],
    ["simulate", s2, *small, "--periods", "30", "--out", W("sim"), "--json"],
    ["picture", W("sim/snapshots/snapshot_00000000.h5"), "--out", W("top.svg"), "--json"],
    ["sweep", s2, *small, "--param", "box.bowl_drop=0.03,0.04", "--seeds", "1:1", "--periods", "40", "--skip", "0",
     "--out", W("sweep"), "--no-plot", "--json"],
    ["predict", s2, "--json"],
    ["probe", s2, *small, "--trapped", "5", "--trials", "2", "--periods", "40", "--out", W("probe.csv"), "--json"],
    ["ladder", s2, "--out", W("ladder.csv"), "--json"],
    ["calibrate", s2, "--against", W("lattice"), "--skip", "0", "--free", "expansion=0.2:0.8", "--evaluations", "4",
     "--replicates", "1", "--out", W("cal"), "--json"],
    ["plot", W("scan.csv"), "--format", "svg", "--json"],
    ["validate", W("cal/scene.toml"), "--against", W("lattice"), "--skip", "0", "--replicates", "1",
     "--out", W("validation.csv"), "--json"],
]


def no_nan(x):
    raise ValueError(f"{x} in the JSON (not JSON)")


failed = []
for c in commands:
    r = subprocess.run([sb, *c], capture_output=True, text=True)
    if r.returncode != 0:
        failed.append(f"{c[0]}: exit {r.returncode}: {r.stderr.strip()[:300]}")
        continue
    try:
        j = json.loads(r.stdout, parse_constant=no_nan)
    except ValueError as e:
        failed.append(f"{c[0]}: standard output is not one JSON object ({e}): {r.stdout[:200]!r}")
        continue
    if not isinstance(j, (dict, list)) or not j:
        failed.append(f"{c[0]}: empty JSON")
    else:
        print(f"{c[0]}: JSON with {len(j)} entries")
# The CSV dialect, in every CSV written above (and the units a reader needs: periods in T).
import csv  # noqa: E402

tables = []
for root, _, files in os.walk(work):
    tables += [os.path.join(root, f) for f in files if f.endswith(".csv")]
for path in tables:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    name = os.path.relpath(path, work)
    if not rows or rows[0][0].startswith("#"):
        failed.append(f"{name}: opens with a comment line, or is empty")
        continue
    header = rows[0]
    if any(not h or h != h.strip() for h in header) or len(set(header)) != len(header):
        failed.append(f"{name}: header {header}: empty, padded or repeated column names")
    bad = [i for i, r in enumerate(rows[1:], 2) if len(r) != len(header)]
    if bad:
        failed.append(f"{name}: rows {bad[:5]} have another number of fields than the header's {len(header)}")
    for h in header:
        if ("period" in h and "periods" not in h and h.endswith("_period") and "[" not in h):
            failed.append(f"{name}: column {h} has no unit")
for expected in ("scan.csv", "lattice_scan.csv", "branch.csv", "ladder.csv", "validation.csv", "sweep/sweep.csv",
                 "lattice/spectrum.csv"):
    if not os.path.exists(W(expected)):
        failed.append(f"{expected}: not written")
print(f"{len(tables)} CSV files in one dialect")
if failed:
    print("\n".join(failed))
    sys.exit(1)
