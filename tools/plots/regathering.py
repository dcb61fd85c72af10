#!/usr/bin/python3
"""How the heavy cluster regathers after each burst, from a run's snapshots, and whether the next
burst waits for it.

For every snapshot of RUN (a `simulate` run directory analysed by `shallowbox analyze`, with
snapshots every few periods) the heavy grains' horizontal distances from the box centre (the
bowl's centre); for every burst with one after it and from --skip on: the 25th, 50th and 75th
percentile of those distances and their quadratic mean (delta about the box centre). For each
measure r: the burst's expansion 2 ln(max r after the peak / mean r in the 150 periods before the
burst's start, from the previous burst's end on), and its regathering time: the periods from the
peak until r is back within 10 % of its rise (the threshold analyze's recompaction_time uses for
delta).  Then the next burst's onset (its start, periods after the peak) against them.

With a light species, also the light gas: its grains' median distance from the box centre and
how many of them touch the cluster (two or more heavy grains within 1.3 sigma), by the time
since a burst's peak and 10 periods before the next burst.

Prints, per measure: the mean expansion and its spread, the regathering time and its spread, the
slope of the regathering time on the expansion (the bowl law's 1/(2K) if the cluster regathers
as one lone grain would), the correlation of the onset with the regathering time and the slope of
the onset on the expansion; then the onset by quintile of the median radius's regathering time.

  /usr/bin/python3 tools/plots/regathering.py RUN [--skip 2000]
"""
import argparse
import glob
import json
import os
import sys

import h5py
import numpy as np


def fail(msg):
    sys.exit("regathering.py: " + msg)


def radii(run):
    """Per snapshot: the period, the heavy grains' sorted distances from the box centre, and (with
    a light species) the light grains' median distance from it and how many light grains have at
    least two heavy grains within 1.3 sigma (in contact with the cluster; NaN without one)."""
    files = sorted(glob.glob(os.path.join(run, "snapshots", "snapshot_*.h5")))
    if len(files) < 10:
        fail("%s: fewer than 10 snapshots (set simulation.snapshot_every to a few periods)" % run)
    T, R, RL, NL = [], [], [], []
    for fn in files:
        with h5py.File(fn) as f:
            roles = f.attrs["species_roles"]
            roles = (roles.decode() if isinstance(roles, bytes) else str(roles)).split(",")
            h = roles.index("heavy")
            sp, p = f["species"][:], f["position"][:]
            c = np.array([f.attrs["length_x"], f.attrs["length_y"]]) / 2
            H = p[sp == h]
            R.append(np.sort(np.hypot(H[:, 0] - c[0], H[:, 1] - c[1])))
            T.append(int(f.attrs["period"]))
            L = p[sp == roles.index("light")] if "light" in roles else np.zeros((0, 3))
            if len(L):
                d = np.hypot(L[:, None, 0] - H[None, :, 0], L[:, None, 1] - H[None, :, 1])
                RL.append(np.median(np.hypot(L[:, 0] - c[0], L[:, 1] - c[1])))
                NL.append(float(((d < 1.3).sum(1) >= 2).sum()))
            else:
                RL.append(np.nan), NL.append(np.nan)
    return np.array(T), np.array(R), np.array(RL), np.array(NL)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("--skip", type=int, default=2000)
    a = ap.parse_args()
    an = os.path.join(a.run, "analysis.json")
    if not os.path.exists(an):
        fail("%s missing: run shallowbox analyze %s first" % (an, a.run))
    bursts = [b for b in json.load(open(an))["burst_list"] if b["start"] >= a.skip]
    T, R, RL, NL = radii(a.run)
    n = R.shape[1]
    heavy = {"r25": R[:, n // 4], "r50": R[:, n // 2], "r75": R[:, (3 * n) // 4], "delta": np.sqrt((R ** 2).mean(1))}
    light = not np.isnan(RL).all()
    measures = dict(heavy, **({"light": RL} if light else {}))  # the light gas's median distance regathers too
    rows = {k: [] for k in measures}
    onset = []
    for i in range(1, len(bursts) - 1):
        b, nxt = bursts[i], bursts[i + 1]["start"]
        after = (T >= b["peak"]) & (T < nxt)
        before = (T >= max(bursts[i - 1]["end"], b["start"] - 150)) & (T < b["start"])
        if after.sum() < 5 or before.sum() < 3:
            continue
        onset.append(nxt - b["peak"])
        for k, x in measures.items():
            x0, top = x[before].mean(), x[after].max()
            t_top = T[after][np.argmax(x[after])]
            back = after & (T >= t_top) & (x <= x0 + 0.1 * (top - x0))
            rows[k].append((2 * np.log(top / x0), T[back][0] - b["peak"] if back.any() else np.nan))
    onset = np.array(onset, float)
    if len(onset) < 10:
        fail("%s: fewer than 10 bursts with snapshots around them" % a.run)
    print("%s: %d bursts; onset of the next burst %.0f +- %.0f T after the peak" % (a.run, len(onset), onset.mean(), onset.std()))
    for k in heavy:
        e, back = (np.array(x) for x in zip(*rows[k]))
        ok = ~np.isnan(back)
        print("  %-5s expansion %.2f +- %.2f; regathered (%d%%) %.0f +- %.0f T after the peak, %.0f T per unit of ln area; "
              "onset: r with the regathering %+.2f, %.0f T per unit of ln area" % (
                  k, e.mean(), e.std(), round(100 * ok.mean()), back[ok].mean(), back[ok].std(),
                  np.polyfit(e[ok], back[ok], 1)[0], np.corrcoef(back[ok], onset[ok])[0, 1], np.polyfit(e, onset, 1)[0]))
    e, back = (np.array(x) for x in zip(*rows["r50"]))
    ok = ~np.isnan(back)
    q = np.quantile(back[ok], [0, 0.2, 0.4, 0.6, 0.8, 1])
    cells = []
    for lo, hi in zip(q[:-1], q[1:]):
        m = ok & (back >= lo) & (back <= hi)
        cells.append("%.0f-%.0f T: %.0f +- %.0f (%d)" % (lo, hi, onset[m].mean(), onset[m].std(), m.sum()))
    print("  onset by the median radius's regathering time: " + "; ".join(cells))
    if light:
        # The light gas: pushed out by a burst, back in contact with the cluster before the next.
        lags = (-20, 0, 50, 100, 200, 300, 400)
        for name, x in (("light grains' median distance from the centre [sigma]", RL),
                        ("light grains with 2 or more heavy grains within 1.3 sigma", NL)):
            prof = []
            for lag in lags:
                v = [x[min(np.searchsorted(T, b["peak"] + lag), len(T) - 1)] for i, b in enumerate(bursts[1:-1], 1)
                     if bursts[i - 1]["end"] < b["peak"] + lag < bursts[i + 1]["start"] - 5]
                prof.append("%d T: %.1f" % (lag, np.mean(v)) if v else "%d T: -" % lag)
            at = [x[min(np.searchsorted(T, bursts[i + 1]["start"] - 10), len(T) - 1)] for i in range(1, len(bursts) - 1)]
            print("  %s, by the time since a burst's peak (mean over the bursts the next has not come by): %s; 10 T before "
                  "the next burst %.1f +- %.1f" % (name, ", ".join(prof), np.mean(at), np.std(at)))
        # The light gas's return: back within 10 % of how far the burst pushed it out, as the radii above.
        push = np.array([x[0] for x in rows["light"]]) / 2  # ln(max / before) of the light grains' median distance
        back = np.array([x[1] for x in rows["light"]])
        e50 = np.array([x[0] for x in rows["r50"]])
        print("  the light gas pushed out by a burst: its median distance x%.2f +- %.2f; r with the median radius's expansion "
              "%+.2f, with the onset %+.2f" % (np.exp(push).mean(), np.exp(push).std(), np.corrcoef(push, e50)[0, 1],
                                               np.corrcoef(push, onset)[0, 1]))
        ok = ~np.isnan(back)
        if ok.sum() >= 5:
            print("  the light grains' median distance back within 10 %% of its rise (%d bursts): %.0f +- %.0f T after the peak; "
                  "onset: r with it %+.2f, %.0f +- %.0f T after it" % (
                      ok.sum(), back[ok].mean(), back[ok].std(), np.corrcoef(back[ok], onset[ok])[0, 1],
                      (onset[ok] - back[ok]).mean(), (onset[ok] - back[ok]).std()))


if __name__ == "__main__":
    main()
