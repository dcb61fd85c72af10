"""Figures of 'shallowbox analyze' (run by it; Debian's /usr/bin/python3 with matplotlib, h5py).

timeseries.png: E_Hh, E_Hv (with the maps tier's fixed-point energy) and sigma_Hz against
time in periods T, bursts shaded (the paper's Figure 2).  spectrum.png: the Welch PSDs of
delta (the paper's Figure 3) and E_Hh with their peaks.  Reads DIR/observables.h5, DIR/analysis.json,
DIR/spectrum.csv; computes nothing the toolkit has not already computed.
"""
import json
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

run = sys.argv[1]
with open(f"{run}/analysis.json") as f:
    a = json.load(f)
with h5py.File(f"{run}/observables.h5", "r") as h:
    ehh, ehv, sz = h["E_Hh"][:], h["E_Hv"][:], h["sigma_Hz"][:]
t = np.arange(len(ehh))

fig, ax = plt.subplots(3, 1, sharex=True, figsize=(9, 7))
for axis in ax:
    for b in a["burst_list"]:
        axis.axvspan(b["start"], b["end"], color="orange", alpha=0.25, lw=0)
ax[0].semilogy(t, np.maximum(ehh, 1e-12), lw=0.8)
ax[0].set_ylabel(r"$E_{Hh}$ [$m_L(\sigma\omega)^2$]")
ax[1].plot(t, ehv, lw=0.8)
if a.get("fixed_point_energy") is not None:
    ax[1].axhline(a["fixed_point_energy"], color="k", ls="--", lw=1, label="fixed point (maps tier)")
    ax[1].legend(loc="upper right")
ax[1].set_ylabel(r"$E_{Hv}$ [$m_L(\sigma\omega)^2$]")
ax[2].plot(t, sz, lw=0.8)
ax[2].set_ylabel(r"$\sigma_{Hz}$ [$\sigma$]")
ax[2].set_xlabel("t [T]")
ax[0].set_title(f"{run}: {a['bursts']} bursts (shaded)")
fig.tight_layout()
fig.savefig(f"{run}/timeseries.png", dpi=110)

f, p, pd = np.loadtxt(f"{run}/spectrum.csv", delimiter=",", skiprows=1, unpack=True)  # frequency, PSD(E_Hh), PSD(delta)
fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
for ax, power, key, what, units in [(axes[0], pd, "psd_delta_peak", r"$\delta$", r"$\sigma^2$ T"),
                                    (axes[1], p, "psd_peak", r"$E_{Hh}$", r"$(m_L(\sigma\omega)^2)^2$ T")]:
    ax.loglog(f[1:], power[1:], lw=1)
    if a.get(key + "_period"):
        # A peak is drawn as one only when it stands out of the AR(1) surrogates (p < 0.05).
        significant = a.get(key + "_significant", False)
        ax.axvline(1 / a[key + "_period"], color="r" if significant else "0.6", ls=":",
                   label=(f"peak {a[key + '_period']:.0f} T, Q {a[key + '_q']:.2f}, p {a[key + '_p_value']:.3f}"
                          if significant else
                          f"no significant peak (highest {a[key + '_period']:.0f} T, p {a[key + '_p_value']:.2f})"))
        ax.legend()
    ax.set_xlabel("frequency [1/T]")
    ax.set_ylabel(f"PSD of {what} [{units}]")
fig.tight_layout()
fig.savefig(f"{run}/spectrum.png", dpi=110)
