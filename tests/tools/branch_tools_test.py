#!/usr/bin/env python3
"""tools/plots/branch_bursts.py and tools/plots/regathering.py.

branch_bursts.py: every edit does what its help says to a real snapshot, and the edited state is
one the simulator accepts (`simulate --initial`, which refuses overlaps); a whole branching on a
short parent run with a hand-written burst list gives one row per copy, the onset found where
E_Hh first exceeds the level; --summarise gives the means and spreads computed here.
regathering.py: on snapshots built by hand (heavy grains on a ring whose radius jumps by a known
factor at each "burst" and decays back with a known time), the expansion, the regathering time
and the onset it prints are the ones built in.

    branch_tools_test.py SHALLOWBOX MODELS BRANCH_SCRIPT REGATHERING_SCRIPT WORKDIR
"""
import csv
import importlib.util
import json
import math
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

sb, models, branch_script, regather_script, work = sys.argv[1:6]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
scene = os.path.join(models, "S2_A0.062.toml")

# A short parent: 60 periods, a snapshot every 10.
parent = os.path.join(work, "parent")
subprocess.run([sb, "simulate", scene, "--periods", "60", "--set", "simulation.snapshot_every=10", "--out", parent],
               check=True, capture_output=True)
spec = importlib.util.spec_from_file_location("branch_bursts", branch_script)
bb = importlib.util.module_from_spec(spec)
spec.loader.exec_module(bb)
src = os.path.join(parent, "snapshots", "snapshot_00000030.h5")
with h5py.File(src) as f:
    sp0, pos0, vel0, spin0 = f["species"][:], f["position"][:], f["velocity"][:], f["spin"][:]
    h, l = bb.heavy_index(f)
bowl_c = bb.bowl_curvature(os.path.join(parent, "scene.toml"))
assert bowl_c > 0, bowl_c
fixed = (float(np.median(pos0[sp0 == h, 2])), float(np.median(vel0[sp0 == h, 2])))


def edited(intervention):
    path = os.path.join(work, intervention + ".h5")
    shutil.copy(src, path)
    e, s = bb.edit(path, intervention, fixed, bowl_c, np.random.default_rng(3))
    with h5py.File(path) as f:
        arrays = f["position"][:], f["velocity"][:], f["spin"][:]
    # The simulator takes it (it refuses overlapping grains, grains through a plate or a wall).
    run = subprocess.run([sb, "simulate", scene, "--initial", path, "--periods", "2", "--out", os.path.join(work, "run_" + intervention)],
                         capture_output=True, text=True)
    assert run.returncode == 0, (intervention, run.stderr)
    return (e, s) + arrays


H, L = sp0 == h, sp0 == l
e, s, pos, vel, spin = edited("spin0")
assert e == len(sp0) and not spin.any() and (pos == pos0).all() and (vel == vel0).all()
e, s, pos, vel, spin = edited("heavy_spin0")
assert e == H.sum() and not spin[H].any() and (spin[L] == spin0[L]).all()
e, s, pos, vel, spin = edited("light_spin0")
assert e == L.sum() and not spin[L].any() and (spin[H] == spin0[H]).all()
e, s, pos, vel, spin = edited("light_cold")
assert (vel[L, :2] == 0.5 * vel0[L, :2]).all() and (vel[L, 2] == vel0[L, 2]).all() and (vel[H] == vel0[H]).all()
e, s, pos, vel, spin = edited("heavy_lock")
moved = H & (pos[:, 2] != pos0[:, 2])
assert e + s == H.sum() and e >= 0.8 * H.sum(), (e, s)
locked = H & (np.abs(pos[:, 2] - fixed[0]) < 1e-12)
assert locked.sum() == e and (vel[locked, :2] == 0).all() and (np.abs(vel[locked, 2] - fixed[1]) < 1e-12).all()
assert not spin[locked].any() and (pos[:, :2] == pos0[:, :2]).all()
e, s, pos, vel, spin = edited("positions_only")
assert sorted(map(tuple, vel[L])) == sorted(map(tuple, vel0[L])) and (pos[L] == pos0[L]).all()
e, s, pos, vel, spin = edited("heavy_expand")
centre = np.array([33.0, 33.0]) / 2
m = H & (pos[:, 0] != pos0[:, 0])
assert m.sum() == e and np.allclose(pos[m, :2] - centre, 1.1 * (pos0[m, :2] - centre))
e, s, pos, vel, spin = edited("untrap")
m = np.nonzero(L & (pos[:, 0] != pos0[:, 0]))[0]
assert len(m) == e
for i in m:
    assert np.min(np.hypot(pos0[H, 0] - pos[i, 0], pos0[H, 1] - pos[i, 1])) >= 4.0 and (vel[i] == vel0[i]).all()

e, s, pos, vel, spin = edited("light_scatter")
assert e + s == L.sum() and e >= 0.95 * L.sum() and (pos[H] == pos0[H]).all() and (vel == vel0).all() and (pos[:, 2] == pos0[:, 2]).all()

# A whole branching: the parent's analysis.json with a burst list written by hand (peaks at 10 and
# 40, the next one starting at 50) and a level the quiet parent crosses at once: every copy's
# onset is then lag + quiet + the first period above the level.
with h5py.File(os.path.join(parent, "observables.h5")) as f:
    e_hh = f["E_Hh"][:]
level = float(np.median(e_hh)) * 0.5
json.dump({"burst_list": [{"start": 5, "peak": 10, "end": 15, "size": 0.3}, {"start": 50, "peak": 52, "end": 55, "size": 0.4},
                          {"start": 58, "peak": 59, "end": 60, "size": 0.2}],
           "burst_threshold": 0.5, "E_Hh_baseline": float(np.median(e_hh))}, open(os.path.join(parent, "analysis.json"), "w"))
out = os.path.join(work, "branches")
run = subprocess.run(["/usr/bin/python3", branch_script, parent, out, "--bursts", "0", "--lag", "20", "--copies", "2",
                      "--interventions", "none,spin0", "--periods", "12", "--quiet", "2", "--sb", sb], capture_output=True, text=True)
assert run.returncode == 0, run.stderr
rows = list(csv.DictReader(open(os.path.join(out, "branches.csv"))))
assert len(rows) == 4 and {r["intervention"] for r in rows} == {"none", "spin0"}, rows
for r in rows:
    assert r["lag[T]"] == "20" and r["burst"] == "0", r
    onset = int(r["onset[T since the peak]"])
    assert 22 <= onset < 32, onset  # within the 12-period branch, after the 2 quiet ones
with h5py.File(os.path.join(parent, "observables.h5")) as f:
    d = f["delta"][:]
want = 2 * math.log(d[5:50].max() / d[0:5].mean())
assert abs(float(rows[0]["expansion"]) - want) < 1e-4, (rows[0]["expansion"], want)
# --summarise: the mean over bursts and the spreads, from the rows.
summary = subprocess.run(["/usr/bin/python3", branch_script, "--summarise", out], check=True, capture_output=True, text=True).stdout
o = [int(r["onset[T since the peak]"]) for r in rows if r["intervention"] == "none"]
assert ("none (lag 20-20 T, 1 bursts x 2 copies): median onset %.0f T after the peak; between the bursts' medians sd 0 T; "
        "within a burst's copies %.0f T (IQR/1.349); 0 of 2 copies later than 1.5 x the median") % (
    np.median(o), (np.percentile(o, 75) - np.percentile(o, 25)) / 1.349) in summary, summary
# --describe: the branch point's light gas, unedited (the snapshot's own, as light_contact measures
# it on the file) and as light_scatter leaves it; nothing run.
desc = subprocess.run(["/usr/bin/python3", branch_script, parent, out, "--bursts", "0", "--lag", "20", "--interventions",
                       "none,light_scatter", "--describe"], check=True, capture_output=True, text=True).stdout.splitlines()
assert desc[0] == "burst,intervention,light median distance [sigma],light grains touching the cluster" and len(desc) == 3, desc
r, n = bb.light_contact(src)
assert desc[1] == "0,none,%.2f,%d" % (r, n) and desc[2].startswith("0,light_scatter,"), (desc, r, n)
# Refusals: an unknown intervention, a parent without analysis.json.
bad = subprocess.run(["/usr/bin/python3", branch_script, parent, out, "--bursts", "0", "--interventions", "melt"], capture_output=True, text=True)
assert bad.returncode != 0 and "'melt' is not one of" in bad.stderr, bad.stderr
os.remove(os.path.join(parent, "analysis.json"))
bad = subprocess.run(["/usr/bin/python3", branch_script, parent, out, "--bursts", "0"], capture_output=True, text=True)
assert bad.returncode != 0 and "run shallowbox analyze" in bad.stderr, bad.stderr

# regathering.py on hand-made snapshots: 100 heavy grains on rings; after each peak (every 400
# periods) every radius is f(t) = 1 + 0.3 exp(-(t - peak)/40) times its own; each burst starts 5
# periods before its peak, so the next one starts 395 periods after a peak.
ring = os.path.join(work, "ring")
os.makedirs(os.path.join(ring, "snapshots"))
rng = np.random.default_rng(1)
r0 = np.sqrt(np.linspace(1, 49, 100))
phi = rng.uniform(0, 2 * np.pi, 100)
peaks = list(range(200, 6000, 400))
def f_r(t):
    last = max([p for p in peaks if p <= t], default=None)
    return 1.0 + (0.3 * math.exp(-(t - last) / 40.0) if last is not None else 0.0)
# And 60 light grains on a circle of radius rho(t) = 12 + 4 exp(-(t - peak)/40), too far from the
# heavy grains (at most 9.1 sigma out) to touch them.
psi = np.linspace(0, 2 * np.pi, 60, endpoint=False)
def rho(t):
    last = max([p for p in peaks if p <= t], default=None)
    return 12.0 + (4.0 * math.exp(-(t - last) / 40.0) if last is not None else 0.0)
for t in range(0, 6000, 5):
    with h5py.File(os.path.join(ring, "snapshots", "snapshot_%08d.h5" % t), "w") as f:
        heavy = np.stack([16.5 + f_r(t) * r0 * np.cos(phi), 16.5 + f_r(t) * r0 * np.sin(phi), np.full(100, 0.8)], 1)
        light = np.stack([16.5 + rho(t) * np.cos(psi), 16.5 + rho(t) * np.sin(psi), np.full(60, 0.8)], 1)
        f["position"] = np.concatenate([heavy, light])
        f["species"] = np.concatenate([np.ones(100, np.int32), np.zeros(60, np.int32)])
        f.attrs["species_roles"] = "light,heavy"
        f.attrs["length_x"], f.attrs["length_y"], f.attrs["period"] = 33.0, 33.0, float(t)
json.dump({"burst_list": [{"start": p - 5, "peak": p, "end": p + 20, "size": 0.4} for p in peaks]},
          open(os.path.join(ring, "analysis.json"), "w"))
text = subprocess.run(["/usr/bin/python3", regather_script, ring, "--skip", "0"], check=True, capture_output=True, text=True).stdout
# What the construction gives (every measure scales with f): the mean f in the 150 periods before
# a start (from the last burst's end on), the expansion 2 ln(1.3 / it), back within 10 % of the rise.
p = peaks[1]
before = np.mean([f_r(t) for t in range(p - 5 - 150, p - 5, 5)])
expansion = 2 * math.log(1.3 / before)
back = next(d for d in range(0, 400, 5) if f_r(p + d) <= before + 0.1 * (1.3 - before))
assert "onset of the next burst 395 +- 0 T after the peak" in text, text
for k in ("r25", "r50", "r75", "delta"):
    assert ("  %-5s expansion %.2f +- 0.00; regathered (100%%) %.0f +- 0 T" % (k, expansion, back)) in text, (text, expansion, back)
# (400 T after a peak the next burst has come in every interval: no value there.)
want = ", ".join("%d T: %.1f" % (lag, rho(p + lag)) for lag in (-20, 0, 50, 100, 200, 300)) + ", 400 T: -"
assert "light grains' median distance from the centre [sigma], by the time since a burst's peak (mean over the bursts the next has not come by): %s; 10 T before the next burst %.1f +- 0.0" % (want, rho(p + 385)) in text, text
assert "light grains with 2 or more heavy grains within 1.3 sigma, by the time since a burst's peak (mean over the bursts the next has not come by): -20 T: 0.0, 0 T: 0.0" in text, text
lb = np.mean([rho(t) for t in range(p - 5 - 150, p - 5, 5)])
lback = next(d for d in range(0, 400, 5) if rho(p + d) <= lb + 0.1 * (16.0 - lb))
assert "the light gas pushed out by a burst: its median distance x%.2f +- 0.00" % (16.0 / lb) in text, text
assert "the light grains' median distance back within 10 %% of its rise (13 bursts): %.0f +- 0 T after the peak" % lback in text, text
assert "%.0f +- 0 T after it" % (395 - lback) in text, text
bad = subprocess.run(["/usr/bin/python3", regather_script, os.path.join(work, "nowhere")], capture_output=True, text=True)
assert bad.returncode != 0 and "run shallowbox analyze" in bad.stderr, bad.stderr
print("ok")
