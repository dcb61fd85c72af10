#!/usr/bin/env python3
"""What the Python module costs over the C++ it calls (docs/PERFORMANCE.md, "Python module").

    PYTHONPATH=build/release/python /usr/bin/python3 bench/python_bench.py build/release

1. sb.fixed_points on S2's heavy grain (all period-1 orbits, biparabolic, gravity), one thread:
   the median of 20 calls against bench_maps' BM_AllFixedPoints/biparabolic (the same search in
   C++), run here too.
2. A 100 x 100 stability scan (drive.amplitude x species.heavy.restitution, both cores): the
   sb.scan call against the whole `shallowbox scan` command writing its CSV, in turn, 5 each.
"""
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import shallowbox as sb

build = sys.argv[1] if len(sys.argv) > 1 else "build/release"
here = os.path.dirname(os.path.abspath(__file__))
scene_path = os.path.join(here, "..", "models", "S2_A0.062.toml")
scene = sb.Scene.load(scene_path)

# 1. fixed points, one thread (the search is serial; OMP_NUM_THREADS for the benchmark binary)
calls = []
for _ in range(20):
    t = time.perf_counter()
    orbits = sb.fixed_points(scene, species="heavy")
    calls.append(time.perf_counter() - t)
python_ms = statistics.median(calls) * 1e3
out = subprocess.run([os.path.join(build, "bench", "bench_maps"), "--benchmark_filter=BM_AllFixedPoints/biparabolic",
                      "--benchmark_min_time=0.5", "--benchmark_format=json"], capture_output=True, text=True,
                     env=dict(os.environ, OMP_NUM_THREADS="1"), check=True)
cpp_ms = json.loads(out.stdout)["benchmarks"][0]["real_time"]  # in ms (the benchmark's unit)
print(f"fixed_points (all period-1 orbits, {len(orbits)} found): Python {python_ms:.2f} ms, C++ {cpp_ms:.2f} ms, "
      f"ratio {python_ms / cpp_ms:.3f}")

# 2. a 10^4-cell scan: the Python call against the whole command, in turn
cli = os.path.join(build, "tools", "shallowbox")
py_s, cli_s = [], []
with tempfile.TemporaryDirectory() as tmp:
    for k in range(5):
        t = time.perf_counter()
        sb.scan(scene, "drive.amplitude", 0.005, 0.2, 100, axis2=("species.heavy.restitution", 0.5, 0.99, 100))
        py_s.append(time.perf_counter() - t)
        t = time.perf_counter()
        subprocess.run([cli, "scan", scene_path, "--species", "heavy", "--param", "drive.amplitude=0.005:0.2:100",
                        "--param", "species.heavy.restitution=0.5:0.99:100", "--out", os.path.join(tmp, f"s{k}.csv")],
                       check=True, capture_output=True)
        cli_s.append(time.perf_counter() - t)
ratios = [p / c for p, c in zip(py_s, cli_s)]
print(f"scan 100 x 100: Python {statistics.median(py_s):.3f} s, CLI {statistics.median(cli_s):.3f} s, "
      f"ratio pair by pair: median {statistics.median(ratios):.3f} (min {min(ratios):.3f}, max {max(ratios):.3f})")
