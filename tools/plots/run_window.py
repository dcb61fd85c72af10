#!/usr/bin/python3
"""A window of a simulate run's per-period observables, for reading one burst cycle:
E_Hh and E_Lh (log), E_Hv with the maps tier's fixed point, sigma_Hz, delta, and the largest
heavy cluster's size and area fraction; bursts shaded.  Reads RUN/observables.h5 and
RUN/analysis.json (from `shallowbox analyze` or `sweep`); only draws.
    run_window.py RUN FROM TO OUT.png      (FROM, TO in periods T)"""
import json
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

run, t0, t1, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
a = json.load(open(f"{run}/analysis.json"))
with h5py.File(f"{run}/observables.h5", "r") as h:
    col = {k: h[k][t0:t1] for k in h.keys()}
t = np.arange(t0, t0 + len(col["E_Hh"]))
fig, ax = plt.subplots(5, 1, sharex=True, figsize=(9, 9.5))
for axis in ax:
    for b in a.get("burst_list", []):
        if b["end"] >= t0 and b["start"] <= t1:
            axis.axvspan(max(b["start"], t0), min(b["end"], t1), color="orange", alpha=0.25, lw=0)
ax[0].semilogy(t, np.maximum(col["E_Hh"], 1e-12), lw=0.8, label="$E_{Hh}$ (heavy)")
ax[0].semilogy(t, np.maximum(col["E_Lh"], 1e-12), lw=0.8, label="$E_{Lh}$ (light)", alpha=0.8)
ax[0].set_ylabel(r"[$m_L(\sigma\omega)^2$]")
ax[0].legend(loc="lower right", fontsize=8)
ax[1].plot(t, col["E_Hv"], lw=0.8)
if a.get("fixed_point_energy") is not None:
    ax[1].axhline(a["fixed_point_energy"], color="k", ls="--", lw=1, label="fixed point at the centre's gap")
    ax[1].legend(loc="lower right", fontsize=8)
ax[1].set_ylabel(r"$E_{Hv}$ [$m_L(\sigma\omega)^2$]")
ax[2].plot(t, col["sigma_Hz"], lw=0.8)
ax[2].set_ylabel(r"$\sigma_{Hz}$ [$\sigma$]")
ax[3].plot(t, col["delta"], lw=0.8)
ax[3].set_ylabel(r"$\delta$ [$\sigma$]")
if "cluster_size" in col:
    ax[4].plot(t, col["cluster_size"], lw=0.8, label="heavy grains in the largest cluster")
    ax[4].set_ylabel("cluster size")
    twin = ax[4].twinx()
    twin.plot(t, col["cluster_area_fraction"], lw=0.8, color="C1")
    twin.set_ylabel("area fraction", color="C1")
ax[4].set_xlabel("t [T]")
ax[4].set_xlim(t[0], t[-1])
ax[0].set_title(f"{run}: periods {t0}-{t1}", fontsize=9)
fig.tight_layout()
fig.savefig(out, dpi=100)
