#!/usr/bin/env python3
"""tools/plots/density_table.py end to end: an analysed lattice run (which writes the simulator's
cluster columns) paired with itself gives one row per bin with the same area fraction and the
same attempts in both columns, as analysis.json has them, and a second table with the quiet
periods and attempt rates of gas_after_burst; --plot draws a PNG; a run without
analysis.json exits non-zero naming it and what to run.

    density_table_test.py SHALLOWBOX MODELS SCRIPT WORKDIR
"""
import json
import os
import shutil
import subprocess
import sys

sb, models, script, work = sys.argv[1:5]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
run = os.path.join(work, "lattice")
subprocess.run([sb, "lattice", os.path.join(models, "S2_A0.062.toml"), "--periods", "20000", "--out", run],
               check=True, capture_output=True)
subprocess.run([sb, "analyze", run, "--skip", "1000", "--no-plots"], check=True, capture_output=True)
a = json.load(open(os.path.join(run, "analysis.json")))
bins = [b for b in a["cluster_after_burst"] if b["area_fraction"] is not None]
assert bins, "the lattice run has no cluster_after_burst bins"
png = os.path.join(work, "density.png")
out = subprocess.run(["/usr/bin/python3", script, "--plot", png, "%s=%s" % (run, run)], check=True,
                     capture_output=True, text=True).stdout
first, second = out.split("\n\n")
rows = [line.split("|")[1:-1] for line in first.splitlines()[2:]]
assert len(rows) == len(bins), (len(rows), len(bins), out)
attempts = {tuple(b["time_since_burst"]): b for b in a["attempts_after_burst"]}
for row, b in zip(rows, bins):
    sim_phi, lat_phi, sim_growth, lat_growth = (c.strip() for c in row[2:6])
    assert sim_phi == lat_phi == "%.3f" % b["area_fraction"], (row, b)
    assert sim_growth == lat_growth, row
    n = attempts[tuple(b["time_since_burst"])]["attempts"]
    assert (sim_growth == "") == (n == 0) and (n == 0 or sim_growth.endswith("(%d)" % n)), (row, n)
# The second table: every bin with quiet periods, its periods and attempt rate as gas_after_burst has them.
gas = [b for b in a["gas_after_burst"] if b["periods"]]
rows = [[c.strip() for c in line.split("|")[1:-1]] for line in second.splitlines()[2:]]
assert len(rows) == len(gas), (len(rows), len(gas), second)
for row, b in zip(rows, gas):
    assert row[2] == row[3] == str(b["periods"]), (row, b)
    assert row[4] == row[5] == ("" if b["attempt_rate"] is None else "%.2e" % b["attempt_rate"]), (row, b)
    assert row[6] == "", row  # a lattice run has no light-grain energy
assert open(png, "rb").read(8) == b"\x89PNG\r\n\x1a\n", "no PNG drawn"
bad = subprocess.run(["/usr/bin/python3", script, "%s=%s" % (work, run)], capture_output=True, text=True)
assert bad.returncode != 0 and "analysis.json" in bad.stderr and "shallowbox analyze" in bad.stderr, bad.stderr
print("density_table: %d bins checked" % len(bins))
