#!/usr/bin/env python3
"""`analyze` on an ensemble directory: each run analysed as `analyze RUN` alone analyses it (the
same numbers), and the pooled statistics are those of all intervals together.  The runs are
lattice runs (bursts in a second; the analysis does not care which tier wrote observables.h5);
an ensemble with a run missing is refused with exit 2.

    ensemble_analysis_test.py SHALLOWBOX MODELS WORKDIR
"""
import json
import math
import os
import shutil
import subprocess
import sys

sb, models, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
s2 = os.path.join(models, "S2_A0.062.toml")
ens = os.path.join(work, "ensemble")
os.makedirs(ens)


def run(*args, rc=0):
    p = subprocess.run([sb, *args], capture_output=True, text=True)
    if p.returncode != rc:
        raise SystemExit(f"{' '.join(args)}: exit {p.returncode}, expected {rc}\n{p.stdout}\n{p.stderr}")
    return p


seeds = [3, 4, 5]
for s in seeds:
    run("lattice", s2, "--set", f"lattice.seed={s}", "--periods", "20000", "--out", os.path.join(ens, f"seed_{s}"))
json.dump({"seeds": [seeds[0], seeds[-1]], "periods": 20000}, open(os.path.join(ens, "ensemble.json"), "w"))

out = json.loads(run("analyze", ens, "--json", "--no-plots", "--surrogates", "20").stdout)
failures = []
check = lambda ok, what: ok or failures.append(what)  # noqa: E731
check(out["ensemble"] is True and out["seeds"] == 3, f"not an ensemble record: {out.keys()}")
intervals = []
means, cvs = [], []
for s, r in zip(seeds, out["runs"]):
    single = json.load(open(os.path.join(ens, f"seed_{s}", "analysis.json")))
    alone = json.loads(run("analyze", os.path.join(ens, f"seed_{s}"), "--json", "--no-plots", "--surrogates", "20").stdout)
    for key in ("bursts", "mean_period", "cv"):
        check(r[key] == alone[key] == single[key], f"seed {s}: {key} {r[key]} / {single[key]} in the ensemble, {alone[key]} alone")
    check(r["seed"] == s, f"seed order {r['seed']} != {s}")
    peaks = [b["peak"] for b in alone["burst_list"]]
    intervals += [b - a for a, b in zip(peaks, peaks[1:])]
    means.append(alone["mean_period"])
    cvs.append(alone["cv"])
n = len(intervals)
m = sum(intervals) / n
sd = math.sqrt(sum((x - m) ** 2 for x in intervals) / (n - 1))
check(out["pooled_intervals"] == n, f"pooled {out['pooled_intervals']} intervals, expected {n}")
check(math.isclose(out["mean_period"], m, rel_tol=1e-12), f"pooled mean {out['mean_period']} != {m}")
check(math.isclose(out["cv"], sd / m, rel_tol=1e-9), f"pooled CV {out['cv']} != {sd / m}")
check(math.isclose(out["mean_period_se"], sd / math.sqrt(n), rel_tol=1e-9), "se of the mean")
cv = sd / m
check(math.isclose(out["cv_se"], cv * math.sqrt((1 + 2 * cv * cv) / (2 * n)), rel_tol=1e-9), "se of the CV")
mm = sum(means) / 3
check(math.isclose(out["seed_mean_period_sd"], math.sqrt(sum((x - mm) ** 2 for x in means) / 2), rel_tol=1e-9),
      "spread of the mean period over seeds")
check(min(means) <= out["mean_period"] <= max(means), "pooled mean outside the runs' means")
# The binned records after a burst pool by summing the runs' counts: the gas bins' periods and
# attempts, and their mean E_Hh weighted by the periods (the lattice's runs have no E_Lh: null).
alones = [json.loads(run("analyze", os.path.join(ens, f"seed_{s}"), "--json", "--no-plots", "--surrogates", "20").stdout)
          for s in seeds]
for k, pooled in enumerate(out["gas_after_burst"]):
    bins = [a["gas_after_burst"][k] for a in alones]
    periods = sum(b["periods"] for b in bins)
    check(pooled["periods"] == periods and pooled["attempts"] == sum(b["attempts"] for b in bins),
          f"gas bin {k}: {pooled} against the runs' {bins}")
    check(pooled["E_Lh"] is None, f"gas bin {k}: E_Lh {pooled['E_Lh']} in a lattice ensemble")
    if periods:
        e = sum(b["E_Hh"] * b["periods"] for b in bins if b["periods"]) / periods
        check(math.isclose(pooled["E_Hh"], e, rel_tol=1e-9), f"gas bin {k}: E_Hh {pooled['E_Hh']} != {e}")
        check(math.isclose(pooled["attempt_rate"], pooled["attempts"] / periods, rel_tol=1e-12), f"gas bin {k}: rate")
check(sum(b["periods"] for b in out["gas_after_burst"]) > 0, "no quiet periods after the bursts")
for k, pooled in enumerate(out["cluster_after_burst"]):
    check(pooled["periods"] == sum(a["cluster_after_burst"][k]["periods"] for a in alones), f"cluster bin {k}")
# The quiet stretches pool the runs' (from each burst's end to the next one's start), and their
# successive pairs stay within a run.
quiet = []
pairs = []
for a in alones:
    q = [b["start"] - p["end"] for p, b in zip(a["burst_list"], a["burst_list"][1:])]
    check(a["quiet_stretches"]["stretches"] == len(q), f"a run's stretches {a['quiet_stretches']['stretches']} != {len(q)}")
    quiet += q
    pairs += list(zip(q, q[1:]))
qs = out["quiet_stretches"]
check(qs["stretches"] == len(quiet) and qs["serial_pairs"] == len(pairs), f"pooled stretches {qs}")
qm = sum(quiet) / len(quiet)
check(math.isclose(qs["mean"], qm, rel_tol=1e-12), f"pooled quiet mean {qs['mean']} != {qm}")
x, y = [p[0] for p in pairs], [p[1] for p in pairs]
mx, my = sum(x) / len(x), sum(y) / len(y)
r = sum((a - mx) * (b - my) for a, b in zip(x, y)) / math.sqrt(sum((a - mx) ** 2 for a in x) * sum((b - my) ** 2 for b in y))
check(math.isclose(qs["serial_correlation"], r, rel_tol=1e-9), f"serial correlation {qs['serial_correlation']} != {r}")
console = run("analyze", ens, "--no-plots", "--surrogates", "20").stdout
check(f"pooled ({n} intervals): mean period" in console and "seed_5" in console, f"console: {console}")
check(f"{len(quiet)} quiet stretches: median" in console, f"console without the quiet stretches: {console}")

# A run of the ensemble missing: refused, naming it.
shutil.rmtree(os.path.join(ens, "seed_4"))
p = run("analyze", ens, "--no-plots", rc=2)
check("the ensemble's runs seed_4 are missing" in p.stderr, f"stderr: {p.stderr}")

if failures:
    print("\n".join(failures))
    sys.exit(1)
print(f"ensemble of 3 lattice runs: {n} pooled intervals, mean {m:.4g} T, CV {cv:.3g}")
