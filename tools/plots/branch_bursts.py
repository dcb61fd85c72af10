#!/usr/bin/python3
"""Branch simulator runs off a run's states after its bursts: when does the next burst come, and
what about the state decides it?

For each chosen burst of a parent run (a `simulate` run directory analysed by `shallowbox
analyze`, with snapshots every few periods), the snapshot LAG periods after the burst's peak is
copied COPIES times (a burst whose next one starts before the lag is left out, said on
standard error: the branches are conditioned on no burst before the lag), each copy's velocities
scaled by 1 + 1e-9 N(0, 1) per component (the engine is deterministic and chaotic, so the copies
sample what the state at LAG leaves open), optionally edited by one intervention, and run with
`shallowbox simulate --initial` for at most --periods periods.  The next burst's onset is the
first period after the first --quiet periods where E_Hh exceeds the parent's burst level
(burst_threshold x the reference of its analysis.json); none within the run: the row's onset is
empty.

Interventions (each a plain edit of the snapshot's arrays; grains whose edit would overlap a
neighbour, a plate or a wall are left as they were and counted):
  none         the control
  spin0        every grain's spin set to 0
  heavy_spin0  the heavy grains' spins set to 0
  light_spin0  the light grains' spins set to 0
  heavy_lock   every heavy grain put on the vertical fixed point at phase 0 (the parent's median
               height and vertical velocity of its heavy grains at period starts) with no
               horizontal velocity and no spin
  light_cold   the light grains' horizontal velocities halved
  heavy_expand   every heavy grain's horizontal distance from the box centre times 1.1 (the
                 cluster's area x 1.21, ln 0.19: the bowl regathers that in 0.095/K)
  heavy_compress the same times 0.93, innermost grains first (ln area -0.145)
  positions_only heavy_lock, and the light grains' velocities and spins permuted among them (seeded
                 by the copy): what is left of the state is where the grains are
  untrap       every light grain trapped in the heavy cluster (at least 4 heavy grains within
               1.3 sigma, as the simulator's cluster diagnostics count them) moved, with its
               velocity, to a random free place at least 4 sigma from every heavy grain
  light_scatter every light grain moved, with its velocity, to a random free place anywhere in
               the box (at its own height): the light gas's arrangement is gone, the heavy
               grains' is kept

Writes OUT/branches.csv (burst, peak [T], the burst's expansion as analyze's burst_expansion
defines it, 2 ln(delta's largest value before the next burst / its mean in the 20 periods before
the burst); its size; lag [T]; intervention; copy; onset [T since the peak];
edited grains; skipped grains) and prints each intervention's mean onset and its spread per
burst.  Runs on --jobs processes.  Reproducible: the perturbations and edits draw from numpy's
default_rng(seed + copy).

--summarise DIR... reads those directories' branches.csv and prints, per directory and
intervention: the median onset over every copy, the spread between the bursts' median onsets,
the spread within a burst's copies (IQR / 1.349), the copies that skipped a beat (later than 1.5
x the median), (with at least 4 bursts) the correlation of a burst's median onset with its
expansion and the slope (T per unit of ln area), and for an edit, its shift against the control
("none" in the same directory): the mean over the bursts of their median onsets' difference, with
its standard error.

  /usr/bin/python3 tools/plots/branch_bursts.py PARENT OUT --bursts 5,6,7 --lag 150 --copies 8 \\
      --interventions none,spin0 [--periods 1200] [--jobs 2] [--sb build/release/tools/shallowbox]
  /usr/bin/python3 tools/plots/branch_bursts.py --summarise OUT1 OUT2 ...

--describe runs nothing and prints (CSV), for copy 0 of every burst and intervention, the branch
point's light gas as edited: the light grains' median distance from the box centre and how many
touch the cluster (two or more heavy grains within 1.3 sigma).
"""
import argparse
import csv
import json
import os
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import h5py
import numpy as np

INTERVENTIONS = ("none", "spin0", "heavy_spin0", "light_spin0", "heavy_lock", "light_cold", "heavy_expand", "heavy_compress", "positions_only", "untrap", "light_scatter")


def fail(msg):
    sys.exit("branch_bursts.py: " + msg)


def heavy_index(f):
    roles = f.attrs["species_roles"]
    roles = (roles.decode() if isinstance(roles, bytes) else str(roles)).split(",")
    if "heavy" not in roles:
        fail("the snapshot has no heavy species")
    return roles.index("heavy"), (roles.index("light") if "light" in roles else -1)


def overlaps(pos, i, new, box, bowl_c):
    """Whether grain i at `new` would overlap another grain, a plate or a wall (at phase 0)."""
    d = pos - new
    d[i] = 10.0
    if np.min(np.einsum("ij,ij->i", d, d)) < 1.0:
        return True
    dx, dy = new[0] - box[0] / 2, new[1] - box[1] / 2
    return new[2] - (0.5 + bowl_c * (dx * dx + dy * dy)) < 0 or box[2] - 0.5 - new[2] < 0


def edit(path, intervention, fixed, bowl_c, rng):
    """Applies one intervention to the snapshot at path in place; returns (edited, skipped)."""
    with h5py.File(path, "r+") as f:
        sp = f["species"][:]
        pos, vel, spin = f["position"][:], f["velocity"][:], f["spin"][:]
        box = np.array([f.attrs["length_x"], f.attrs["length_y"], f.attrs["length_z"]], float)
        h, l = heavy_index(f)
        edited, skipped = edit_arrays(pos, vel, spin, sp, h, l, box, bowl_c, intervention, fixed, rng)
        f["position"][...] = pos
        f["velocity"][...] = vel
        f["spin"][...] = spin
    return edited, skipped


def edit_arrays(pos, vel, spin, sp, h, l, box, bowl_c, intervention, fixed, rng):
    """The intervention on the arrays (in place); returns (edited, skipped)."""
    edited = skipped = 0
    if intervention in ("spin0", "heavy_spin0", "light_spin0"):
        m = np.ones(len(sp), bool) if intervention == "spin0" else sp == (h if intervention == "heavy_spin0" else l)
        spin[m] = 0.0
        edited = int(m.sum())
    elif intervention == "heavy_lock":
        z, vz = fixed
        for i in np.nonzero(sp == h)[0]:
            new = pos[i].copy()
            new[2] = z
            if overlaps(pos, i, new, box, bowl_c):
                skipped += 1
                continue
            pos[i] = new
            vel[i] = [0.0, 0.0, vz]
            spin[i] = 0.0
            edited += 1
    elif intervention in ("heavy_expand", "heavy_compress"):
        f_r = 1.1 if intervention == "heavy_expand" else 0.93
        idx = np.nonzero(sp == h)[0]
        r = np.hypot(pos[idx, 0] - box[0] / 2, pos[idx, 1] - box[1] / 2)
        for i in idx[np.argsort(r) if f_r < 1 else np.argsort(-r)]:  # the moving front first: room for the rest
            new = pos[i].copy()
            new[:2] = box[:2] / 2 + f_r * (pos[i, :2] - box[:2] / 2)
            if overlaps(pos, i, new, box, bowl_c) or not (0.5 <= new[0] <= box[0] - 0.5 and 0.5 <= new[1] <= box[1] - 0.5):
                skipped += 1
                continue
            pos[i] = new
            edited += 1
    elif intervention == "positions_only":
        e1, s1 = edit_arrays(pos, vel, spin, sp, h, l, box, bowl_c, "heavy_lock", fixed, rng)
        m = np.nonzero(sp == l)[0]
        perm = rng.permutation(m)
        vel[m], spin[m] = vel[perm], spin[perm]
        edited, skipped = e1 + len(m), s1
    elif intervention == "untrap":
        H = pos[sp == h]
        for i in np.nonzero(sp == l)[0]:
            d = np.hypot(H[:, 0] - pos[i, 0], H[:, 1] - pos[i, 1])
            if (d < 1.3).sum() < 4:
                continue
            for _ in range(2000):
                new = np.array([rng.uniform(0.5, box[0] - 0.5), rng.uniform(0.5, box[1] - 0.5), pos[i, 2]])
                if np.min(np.hypot(H[:, 0] - new[0], H[:, 1] - new[1])) >= 4.0 and not overlaps(pos, i, new, box, bowl_c):
                    pos[i] = new
                    edited += 1
                    break
            else:
                skipped += 1
    elif intervention == "light_scatter":
        for i in rng.permutation(np.nonzero(sp == l)[0]):
            for _ in range(5000):
                new = np.array([rng.uniform(0.5, box[0] - 0.5), rng.uniform(0.5, box[1] - 0.5), pos[i, 2]])
                if not overlaps(pos, i, new, box, bowl_c):
                    pos[i] = new
                    edited += 1
                    break
            else:
                skipped += 1
    elif intervention == "light_cold":
        m = sp == l
        vel[m, :2] *= 0.5
        edited = int(m.sum())
    return edited, skipped


def perturb(path, rng):
    with h5py.File(path, "r+") as f:
        v = f["velocity"][:]
        f["velocity"][...] = v * (1.0 + 1e-9 * rng.standard_normal(v.shape))


def bowl_curvature(scene_toml):
    # The resolved scene states the bowl's c as a comment: "# derived: bottom contact surface Z(t) + 1/2 + c r^2 with c = ..."
    for line in open(scene_toml):
        if "with c =" in line:
            return float(line.split("with c =")[1].split()[0])
    return 0.0


def summarise(dirs):
    """Per directory and intervention: robust, since a copy now and then skips a beat (an attempt
    that fails, then a long wait): the median onset over every copy, the spread between the
    bursts' median onsets (sd), the spread within a burst's copies (the interquartile range /
    1.349, averaged over the bursts: a Gaussian's sd), the copies later than 1.5 x the median
    (skipped beats), and the correlation of a burst's median onset with its expansion."""
    for d in dirs:
        path = os.path.join(d, "branches.csv")
        if not os.path.exists(path):
            fail("%s missing: run the branches first" % path)
        rows = list(csv.DictReader(open(path)))
        lags = sorted({int(r["lag[T]"]) for r in rows})
        control = {}
        for inter in dict.fromkeys(r["intervention"] for r in rows):
            per, pooled, none = [], [], 0
            for b in sorted({int(r["burst"]) for r in rows if r["intervention"] == inter}):
                rb = [r for r in rows if r["intervention"] == inter and int(r["burst"]) == b]
                o = [float(r["onset[T since the peak]"]) for r in rb if r["onset[T since the peak]"]]
                none += len(rb) - len(o)
                if o:
                    q25, q50, q75 = np.percentile(o, [25, 50, 75])
                    per.append((float(rb[0]["expansion"]), q50, (q75 - q25) / 1.349, b))
                    pooled += o
            if not per:
                continue
            e, m, spread, which = (np.array(x) for x in zip(*per))
            if inter == "none":
                control = dict(zip(which, m))
            med = float(np.median(pooled))
            late = sum(1 for x in pooled if x > 1.5 * med)
            line = ("%s %s (lag %d-%d T, %d bursts x %d copies): median onset %.0f T after the peak; between the bursts' medians "
                    "sd %.0f T; within a burst's copies %.0f T (IQR/1.349); %d of %d copies later than 1.5 x the median") % (
                d, inter, lags[0], lags[-1], len(per), sum(1 for r in rows if r["intervention"] == inter) // len(per), med,
                m.std(), spread.mean(), late, len(pooled))
            if len(per) >= 4 and e.std() > 0:
                line += "; r(expansion, median onset) %+.2f, slope %.0f T per unit of ln area" % (
                    np.corrcoef(e, m)[0, 1], np.polyfit(e, m, 1)[0])
            paired = [mb - control[b] for b, mb in zip(which, m) if b in control]
            if inter != "none" and len(paired) >= 2:
                line += "; against the control, burst by burst: %+.0f +- %.0f T" % (
                    np.mean(paired), np.std(paired, ddof=1) / np.sqrt(len(paired)))
            if none:
                line += "; %d copies without a burst" % none
            print(line)


def expansion(delta, bursts, b):
    """analyze's burst_expansion of burst b: 2 ln(max delta before the next burst / mean delta in the 20 periods before it)."""
    start = bursts[b]["start"]
    lo = max(start - 20, bursts[b - 1]["end"] if b > 0 else 0)
    before = float(np.mean(delta[lo:start])) if start > lo else float(delta[start])
    return 2.0 * np.log(float(np.max(delta[start:bursts[b + 1]["start"]])) / before)


def light_contact(path):
    """The light grains' median distance from the box centre (sigma) and how many have two or more
    heavy grains within 1.3 sigma (touch the cluster), in the snapshot at path."""
    with h5py.File(path) as f:
        h, l = heavy_index(f)
        sp, p = f["species"][:], f["position"][:]
        c = np.array([f.attrs["length_x"], f.attrs["length_y"]]) / 2
    H, L = p[sp == h], p[sp == l]
    d = np.hypot(L[:, None, 0] - H[None, :, 0], L[:, None, 1] - H[None, :, 1])
    return float(np.median(np.hypot(L[:, 0] - c[0], L[:, 1] - c[1]))), int(((d < 1.3).sum(1) >= 2).sum())


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--summarise":
        return summarise(sys.argv[2:])
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("parent")
    ap.add_argument("out")
    ap.add_argument("--bursts", required=True, help="comma-separated indices into the parent's burst_list")
    ap.add_argument("--lag", type=int, default=150, help="periods after the burst's peak (a snapshot must be there)")
    ap.add_argument("--copies", type=int, default=8)
    ap.add_argument("--interventions", default="none")
    ap.add_argument("--periods", type=int, default=1200)
    ap.add_argument("--quiet", type=int, default=20, help="periods after the branch point not searched for an onset")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--sb", default="build/release/tools/shallowbox")
    ap.add_argument("--describe", action="store_true",
                    help="run nothing: print, for copy 0 of every burst and intervention, the branch point's light gas "
                         "(median distance from the centre, grains touching the cluster) as edited")
    a = ap.parse_args()
    chosen = [i.strip() for i in a.interventions.split(",")]
    for i in chosen:
        if i not in INTERVENTIONS:
            fail("--interventions: %r is not one of %s" % (i, ", ".join(INTERVENTIONS)))
    an_path = os.path.join(a.parent, "analysis.json")
    if not os.path.exists(an_path):
        fail("%s missing: run shallowbox analyze %s first" % (an_path, a.parent))
    an = json.load(open(an_path))
    bursts = an["burst_list"]
    level = an["burst_threshold"] * an["E_Hh_baseline"]  # the burst level, whichever the reference
    scene = os.path.join(a.parent, "scene.toml")
    bowl_c = bowl_curvature(scene)
    # The heavy fixed point at period starts: the parent's median over its snapshots' heavy grains.
    snaps = sorted(os.listdir(os.path.join(a.parent, "snapshots")))
    zs, vs = [], []
    for name in [s for s in snaps if s.endswith(".h5")][-50:]:
        with h5py.File(os.path.join(a.parent, "snapshots", name)) as f:
            h, _ = heavy_index(f)
            m = f["species"][:] == h
            zs.append(f["position"][:][m, 2])
            vs.append(f["velocity"][:][m, 2])
    fixed = (float(np.median(np.concatenate(zs))), float(np.median(np.concatenate(vs))))
    periods = sorted(int(s[len("snapshot_"):-3]) for s in snaps if s.startswith("snapshot_") and s.endswith(".h5"))
    with h5py.File(os.path.join(a.parent, "observables.h5")) as f:
        delta = f["delta"][:]
    os.makedirs(a.out, exist_ok=True)
    jobs = []
    for b in [int(x) for x in a.bursts.split(",")]:
        if not 0 <= b < len(bursts) - 1:
            fail("--bursts: %d is not a burst with one after it (0..%d)" % (b, len(bursts) - 2))
        # The first snapshot at or after peak + lag, within 20 periods.
        later = [p for p in periods if bursts[b]["peak"] + a.lag <= p < bursts[b]["peak"] + a.lag + 20]
        if not later:
            fail("burst %d: no snapshot within 20 periods after its peak + %d (simulation.snapshot_every)" % (b, a.lag))
        t0 = later[0]
        if t0 >= bursts[b + 1]["start"]:  # no such state: the branches are conditioned on no burst before the lag
            print("burst %d: left out, its next burst starts %d T after its peak, before the lag" % (
                b, bursts[b + 1]["start"] - bursts[b]["peak"]), file=sys.stderr)
            continue
        src = os.path.join(a.parent, "snapshots", "snapshot_%08d.h5" % t0)
        for inter in chosen:
            for c in range(a.copies):
                jobs.append((b, t0, inter, c, src))

    if a.describe:
        print("burst,intervention,light median distance [sigma],light grains touching the cluster")
        for b, t0, inter, c, src in jobs:
            if c:
                continue
            state = os.path.join(a.out, "describe.h5")
            shutil.copy(src, state)
            rng = np.random.default_rng(a.seed + c)
            perturb(state, rng)
            if inter != "none":
                edit(state, inter, fixed, bowl_c, rng)
            r, n = light_contact(state)
            print("%d,%s,%.2f,%d" % (b, inter, r, n))
            os.remove(state)
        return

    def one(job):
        b, t0, inter, c, src = job
        d = os.path.join(a.out, "b%d_%s_%d" % (b, inter, c))
        shutil.rmtree(d, ignore_errors=True)
        state = d + ".h5"
        shutil.copy(src, state)
        rng = np.random.default_rng(a.seed + c)
        perturb(state, rng)
        edited, skipped = edit(state, inter, fixed, bowl_c, rng) if inter != "none" else (0, 0)
        subprocess.run([a.sb, "simulate", scene, "--initial", state, "--periods", str(a.periods), "--out", d,
                        "--set", "simulation.snapshot_every=%d" % a.periods, "--set", "simulation.checkpoint_every=%d" % a.periods],
                       check=True, stdout=subprocess.DEVNULL)
        with h5py.File(os.path.join(d, "observables.h5")) as f:
            e = f["E_Hh"][:]
        above = np.nonzero(e[a.quiet:] > level)[0]
        lag = t0 - bursts[b]["peak"]
        onset = lag + a.quiet + int(above[0]) if len(above) else None
        shutil.rmtree(d)
        os.remove(state)
        return b, bursts[b]["peak"], "%.4f" % expansion(delta, bursts, b), "%.4f" % bursts[b]["size"], lag, inter, c, onset, edited, skipped

    with ThreadPoolExecutor(a.jobs) as pool:
        rows = list(pool.map(one, jobs))
    with open(os.path.join(a.out, "branches.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["burst", "peak[T]", "expansion", "size", "lag[T]", "intervention", "copy", "onset[T since the peak]", "edited", "skipped"])
        w.writerows(rows)
    print("fixed point at period starts: z %.4f sigma, v_z %.4f sigma omega; burst level %.3g" % (fixed[0], fixed[1], level))
    for b in sorted({r[0] for r in rows}):
        actual = bursts[b + 1]["start"] - bursts[b]["peak"]
        line = ["burst %d (the parent's next onset %d T after the peak):" % (b, actual)]
        for inter in chosen:
            o = [r[7] for r in rows if r[0] == b and r[5] == inter]
            got = [x for x in o if x is not None]
            line.append("%s %s%s" % (inter, ("%.0f +- %.0f" % (np.mean(got), np.std(got))) if got else "-",
                                     "" if len(got) == len(o) else " (%d none)" % (len(o) - len(got))))
        print("  ".join(line))


if __name__ == "__main__":
    main()
