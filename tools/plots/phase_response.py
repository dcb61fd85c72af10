#!/usr/bin/python3
"""How far a lone heavy grain on its stable fixed point is dephased by small random velocity kicks
(issue 16, docs/VALIDATION.md): from `shallowbox fixed-point --json` (the multipliers and
eigenvectors of the bottom-impact map's Jacobian J, in (phase [rad], velocity [sigma omega])), the
sums over n of the squared phase and the squared velocity of J^n e_v, e_v a unit velocity kick:
the stationary phase and velocity variances per unit kick variance of a grain kicked
independently every period.  Only rebuilds J and sums; one line per scene.
    phase_response.py SCENE [--set KEY=VALUE ...] [-- SCENE2 --set ...]"""
import json
import subprocess
import sys

import numpy as np

SB = "build/release/tools/shallowbox"
groups, current = [], []
for a in sys.argv[1:]:
    if a == "--":
        groups.append(current)
        current = []
    else:
        current.append(a)
groups.append(current)
for g in groups:
    out = subprocess.run([SB, "fixed-point", g[0], "--species", "heavy", "--json"] + g[1:],
                         capture_output=True, text=True, check=True).stdout
    orbit = [o for o in json.loads(out)["fixed_points"] if o["stable"]][0]
    V = np.array([[complex(*orbit["eigenvectors"][k][i]) for k in range(2)] for i in range(2)])
    lam = [complex(*m) for m in orbit["multipliers"]]
    J = (V @ np.diag(lam) @ np.linalg.inv(V)).real
    x, phase2, velocity2 = np.array([0.0, 1.0]), 0.0, 0.0
    for _ in range(5000):
        phase2 += x[0] ** 2
        velocity2 += x[1] ** 2
        x = J @ x
    print(f"{' '.join(g)}: sum_n (J^n e_v)_phase^2 = {phase2:.1f} rad^2 per (sigma omega)^2, "
          f"sum_n (J^n e_v)_v^2 = {velocity2:.2f}; "
          f"|multiplier| {abs(lam[0]):.4f}, angle {np.degrees(abs(np.angle(lam[0]))):.1f} deg")
