#!/usr/bin/env bash
# The dephasing model (docs/lattice.md, "Dephasing") against the held-out scenes of
# docs/VALIDATION.md: the same simulator runs (tools/validation.sh makes them; ~1.5 h), the same
# fit as tools/validation.sh with `dephasing` free as a sixth constant and the attempts' growth
# as a fifth statistic per training run, then the same validate.  The trapped light grains'
# intake and release are measured on the training run train_062 (`analyze`: cluster_after_burst,
# docs/lattice.md): 18.0 of 170 heavy grains' sites hold one 400-600 T after a burst (0.106), and
# 18.0 -> 13.2 by 800-1000 T, ln(18.0/13.2) / 400 T = 7.8e-4 per period.  Writes
# docs/validation/dephasing/{calibration.txt,calibration.json,validation.txt,validation.csv,validation.json}
# (~3 min on 2 cores once the runs exist).  The bundled scenes keep tools/validation.sh's fit
# (docs/VALIDATION.md, "Fronts that fail").
#   tools/validation_dephasing.sh
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
sb=${SB:-build/release/tools/shallowbox}
out=docs/validation/dephasing
mkdir -p "$out"
for r in train_062 train_mass5; do
  [ -f "runs/validation/$r/summary.json" ] || { echo "runs/validation/$r missing: run tools/validation.sh first" >&2; exit 2; }
done
rm -rf runs/validation/calibration_dephasing
# The same start as tools/validation.sh, and dephasing from a round 60.
"$sb" calibrate models/S2_A0.062.toml --set lattice.light_trigger=1e-3 --set lattice.compaction_threshold=0.9 \
  --set lattice.expansion=0.3 --set lattice.excitation_share=0.3 --set lattice.light_kick_expansion=1 --set lattice.dephasing=60 \
  --set lattice.trap_intake=0.106 --set lattice.trap_release=7.8e-4 \
  --against runs/validation/train_062 runs/validation/train_mass5 --skip 2000 --periods 100000 --evaluations 200 \
  --statistics mean_period cv mean_peak delta_jump attempt_growth \
  --free light_trigger=1e-5:0.1:log --free compaction_threshold=0.5:0.999 --free expansion=0.02:0.9 \
  --free excitation_share=0.005:1:log --free light_kick_expansion=0:20 --free dephasing=5:2000:log \
  --bootstrap 4 --out runs/validation/calibration_dephasing | tee "$out/calibration.txt"
cp runs/validation/calibration_dephasing/calibration.json "$out/calibration.json"
against=()
for r in train_062 train_mass5 held_055 held_058 held_066 held_062_flat held_062_betaH06 held_062_bowl006 held_062_light200 \
         held_062_h170 held_062_box40 held_062_betaL01 held_062_h176_10seeds held_062_h174_10seeds held_062_h172 \
         held_062_h170_seed2 held_062_mass4 held_062_mass6 held_062_mass10 held_062_eH092 held_062_eH096; do
  against+=("runs/validation/$r")
done
"$sb" validate runs/validation/calibration_dephasing/scene.toml --skip 2000 --against "${against[@]}" \
  --out "$out/validation.csv" --force | tee "$out/validation.txt"
