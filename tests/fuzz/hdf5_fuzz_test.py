#!/usr/bin/python3
"""The HDF5 readers against damaged files: a run's observables.h5 and a snapshot with random
bytes flipped, inserted or cut, read by `shallowbox analyze` and `shallowbox picture`.  Each
must exit 0 (the damage missed anything read) or 2 (refused, naming the file), within its
time limit: never a crash, a sanitizer report, a hang or exit 1.
    hdf5_fuzz_test.py SHALLOWBOX SCENE WORKDIR [CASES]"""
import os
import random
import shutil
import subprocess
import sys

sb, scene, work = sys.argv[1:4]
cases = int(sys.argv[4]) if len(sys.argv) > 4 else int(os.environ.get("SHALLOWBOX_FUZZ_ITERATIONS", "60"))
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
run = os.path.join(work, "run")
subprocess.run([sb, "simulate", scene, "--periods", "40", "--set", "simulation.snapshot_every=20", "--out", run],
               check=True, stdout=subprocess.DEVNULL)
observables = open(os.path.join(run, "observables.h5"), "rb").read()
snapshot_path = os.path.join(run, "snapshots", "snapshot_00000020.h5")
snapshot = open(snapshot_path, "rb").read()
rng = random.Random(17)


def damage(data):
    b = bytearray(data)
    for _ in range(rng.randint(1, 6)):
        i = rng.randrange(len(b))
        kind = rng.randrange(4)
        if kind == 0:
            b[i] ^= 1 << rng.randrange(8)
        elif kind == 1:
            b[i] = rng.randrange(256)
        elif kind == 2:
            b[i:i + 8] = bytes(rng.randrange(256) for _ in range(8))
        else:
            del b[i:]
            break
    return bytes(b)


counts = {0: 0, 2: 0}
failures = []
d = os.path.join(work, "damaged")
for k in range(cases):
    shutil.rmtree(d, ignore_errors=True)
    shutil.copytree(run, d, ignore=shutil.ignore_patterns(".lock", "snapshots"))
    which = k % 2
    if which == 0:
        open(os.path.join(d, "observables.h5"), "wb").write(damage(observables))
        args = [sb, "analyze", d, "--skip", "0", "--no-plots", "--surrogates", "0"]
    else:
        target = os.path.join(work, "damaged_snapshot.h5")
        open(target, "wb").write(damage(snapshot))
        args = [sb, "picture", target, "--out", os.path.join(work, "damaged.svg")]
    try:
        p = subprocess.run(args, capture_output=True, text=True, timeout=60)
    except subprocess.TimeoutExpired:
        failures.append(f"case {k}: {' '.join(args[1:2])} hung (60 s)")
        continue
    if p.returncode not in counts:
        failures.append(f"case {k}: {args[1]} exited {p.returncode}: {p.stderr.strip()[-300:]}")
    else:
        counts[p.returncode] += 1
for f in failures:
    print("FAIL:", f)
print(f"{cases} damaged HDF5 files: {counts[0]} read, {counts[2]} refused (exit 2), {len(failures)} failures")
sys.exit(1 if failures else 0)
