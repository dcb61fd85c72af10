#!/usr/bin/env python3
"""tools/plots/wait_table.py end to end: two analysed lattice runs (two seeds), paired, give one
CSV row whose simulator and lattice columns are the two runs' quiet_stretches as analysis.json
has them; four pairs give the correlations across them on standard error; --plot draws a PNG; a run without analysis.json exits non-zero naming it and what to
run.

    wait_table_test.py SHALLOWBOX MODELS SCRIPT WORKDIR
"""
import csv
import io
import json
import os
import shutil
import subprocess
import sys

sb, models, script, work = sys.argv[1:5]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
runs = []
for seed in (1, 2):
    run = os.path.join(work, "lattice_%d" % seed)
    subprocess.run([sb, "lattice", os.path.join(models, "S2_A0.062.toml"), "--set", "lattice.seed=%d" % seed,
                    "--periods", "20000", "--out", run], check=True, capture_output=True)
    subprocess.run([sb, "analyze", run, "--skip", "1000", "--no-plots"], check=True, capture_output=True)
    runs.append(run)
png = os.path.join(work, "waits.png")
out = subprocess.run(["/usr/bin/python3", script, "--plot", png, "%s=%s" % tuple(runs)], check=True,
                     capture_output=True, text=True).stdout
rows = list(csv.DictReader(io.StringIO(out)))
assert len(rows) == 1 and rows[0]["run"] == "lattice_1", out
for prefix, run in zip(("sim_", "lattice_"), runs):
    a = json.load(open(os.path.join(run, "analysis.json")))
    q = a["quiet_stretches"]
    assert q["stretches"] == a["bursts"] - 1 > 10, (q["stretches"], a["bursts"])
    expected = {"bursts": a["bursts"], "cv": a["cv"], "quiet_median[T]": q["quantiles"]["q50"],
                "quiet_q05[T]": q["quantiles"]["q05"], "quiet_q95[T]": q["quantiles"]["q95"],
                "serial_r": q["serial_correlation"], "expansion_sd": q["expansion_sd"],
                "burst_duration[T]": q["burst_duration_mean"], "burst_size_cv": q["burst_size_cv"],
                "expansion_size_r": q["expansion_size_correlation"], "expansion_slope[T]": q["expansion_slope"]}
    for key, value in expected.items():
        shown = rows[0][prefix + key]
        want = str(value) if isinstance(value, int) else "%.4g" % value
        assert shown == want, (prefix + key, shown, want)
assert open(png, "rb").read(8) == b"\x89PNG\r\n\x1a\n", "no PNG drawn"
# Four pairs: each tier's CV against its burst-size CV across them, as computed here.
pairs = ["%s=%s" % (a, b) for a, b in ((runs[0], runs[1]), (runs[1], runs[0]), (runs[0], runs[0]), (runs[1], runs[1]))]
four = subprocess.run(["/usr/bin/python3", script, *pairs], check=True, capture_output=True, text=True)
q = [json.load(open(os.path.join(r, "analysis.json"))) for r in runs]
cv = [q[i]["cv"] for i in (0, 1, 0, 1)]
size = [q[i]["quiet_stretches"]["burst_size_cv"] for i in (0, 1, 0, 1)]
mx, my = sum(size) / 4, sum(cv) / 4
r = sum((a - mx) * (b - my) for a, b in zip(size, cv)) / (sum((a - mx) ** 2 for a in size) * sum((b - my) ** 2 for b in cv)) ** 0.5
assert "simulator all (4): CV against burst-size CV: Pearson %.2f" % r in four.stderr, (r, four.stderr)
assert "simulator regular (4): the stretch's slope on the expansion" in four.stderr, four.stderr
bad = subprocess.run(["/usr/bin/python3", script, "%s=%s" % (work, runs[0])], capture_output=True, text=True)
assert bad.returncode != 0 and "analysis.json" in bad.stderr and "shallowbox analyze" in bad.stderr, bad.stderr
print("wait_table: one row of %d columns checked" % len(rows[0]))
