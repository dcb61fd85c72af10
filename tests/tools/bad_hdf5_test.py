#!/usr/bin/python3
"""Readers validate what they read: a run's observables.h5 and a snapshot, mutated in the ways
a damaged or foreign file can be, must be refused by `analyze` and `picture` with exit 2 and a
message naming the file and dataset -- never a crash, a huge allocation or numbers from garbage.
    bad_hdf5_test.py SHALLOWBOX SCENE WORKDIR"""
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

sb, scene, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
run = os.path.join(work, "run")
subprocess.run([sb, "simulate", scene, "--periods", "60", "--set", "simulation.snapshot_every=30", "--out", run],
               check=True, stdout=subprocess.DEVNULL)
failures = []


def expect(args, message):
    p = subprocess.run([sb] + args, capture_output=True, text=True, timeout=120)
    if p.returncode != 2 or message not in p.stderr:
        failures.append(f"{' '.join(args)}: exit {p.returncode}, stderr {p.stderr.strip()!r}; expected exit 2 and {message!r}")


def mutated_run(name, change):
    d = os.path.join(work, name)
    shutil.copytree(run, d, ignore=shutil.ignore_patterns(".lock"))
    with h5py.File(os.path.join(d, "observables.h5"), "r+") as f:
        change(f)
    return d


def replace(f, name, data):
    del f[name]
    f[name] = data


n = None
with h5py.File(os.path.join(run, "observables.h5"), "r") as f:
    n = f["E_Hh"].shape[0]
cases = [
    ("two_d", lambda f: replace(f, "E_Hh", np.zeros((n, 2))), "dataset 'E_Hh' is not a column"),
    ("strings", lambda f: replace(f, "E_Hv", np.array([b"x"] * n)), "dataset 'E_Hv' does not hold numbers"),
    ("short", lambda f: replace(f, "sigma_Hz", np.zeros(n - 5)), f"dataset 'sigma_Hz' has {n - 5} rows, E_Hh {n}"),
    ("nan", lambda f: replace(f, "delta", np.r_[np.zeros(n - 1), np.nan]), f"dataset 'delta' has a non-finite value at row {n - 1}"),
    ("rank3", lambda f: replace(f, "E_Hh", np.zeros((n, 1, 1))), "dataset 'E_Hh' has rank 3"),
    ("missing", lambda f: f.__delitem__("E_Hv"), "dataset 'E_Hv' is missing"),
]


def sparse_deflated(f):
    # A deflated, chunked column that claims 10^9 rows but stores almost none of them (HDF5 reads
    # unwritten chunks as fill): more than deflate's largest ratio, so refused, not allocated.
    del f["E_Hh"]
    d = f.create_dataset("E_Hh", shape=(10 ** 9,), dtype="f8", chunks=(65536,), compression="gzip", shuffle=True)
    d[:n] = 1e-5


cases.append(("sparse_deflated", sparse_deflated, "dataset 'E_Hh' claims 1000000000 x 1 values but the file stores only"))
for name, change, message in cases:
    d = mutated_run(name, change)
    expect(["analyze", d, "--skip", "0", "--no-plots"], message)

# A file that is not HDF5 at all.
d = os.path.join(work, "not_hdf5")
shutil.copytree(run, d, ignore=shutil.ignore_patterns(".lock"))
with open(os.path.join(d, "observables.h5"), "w") as f:
    f.write("E_Hh,E_Hv\n1,2\n")
expect(["analyze", d, "--skip", "0", "--no-plots"], "cannot open as an HDF5 file")

# A snapshot whose header claims 4.5 million grains it does not store: refused before allocating.
snap = os.path.join(run, "snapshots", "snapshot_00000030.h5")
big = os.path.join(work, "claims_millions.h5")
shutil.copy(snap, big)
with h5py.File(big, "r+") as f:
    del f["position"]
    f.create_dataset("position", shape=(4_500_000, 3), dtype="f8")  # declared, never written
expect(["picture", big, "--out", os.path.join(work, "big.svg")], "dataset 'position' claims 4500000 x 3 values")
bad_species = os.path.join(work, "bad_species.h5")
shutil.copy(snap, bad_species)
with h5py.File(bad_species, "r+") as f:
    s = f["species"][...]
    s[0] = 7
    replace(f, "species", s)
expect(["picture", bad_species, "--out", os.path.join(work, "s.svg")], "species index out of range")
if os.path.exists(os.path.join(work, "big.svg")) or os.path.exists(os.path.join(work, "s.svg")):
    failures.append("a refused picture left an SVG")

for f in failures:
    print("FAIL:", f)
print(f"{len(cases) + 4 - len(failures)} of {len(cases) + 4} damaged files refused as expected")
sys.exit(1 if failures else 0)
