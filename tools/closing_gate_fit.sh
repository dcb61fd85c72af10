#!/usr/bin/env bash
# The closing gate refitted (docs/VALIDATION.md, "The closing gate, refitted"; docs/lattice.md,
# "Closing gate"): the lattice with the gate on, each run's closing_ready its scene's cluster-probe
# area fraction 300 T after a burst (docs/validation/cluster_probe_expansion.csv, through
# tools/validation_scenes.txt; per-run values, docs/calibration.md), the growth table and the
# closing law as tools/closing_gate.sh has them (measured on train_062 and L_z 1.74).  The five
# constants tools/validation.sh fits are fitted again, from the same round start values and
# against the same statistics, on the gate's training pair train_062 and held_062_h174_10seeds;
# then every validation run but the flat bottom (whose probe has no burst to follow) is predicted
# with its own closing_ready.  Writes runs/closing_gate_fit/ (run_keys.csv, calibration/),
# docs/validation/closing_gate_fit.txt (the fit and the held-out table) and
# docs/validation/closing_gate_fit.csv.  ~6 min on 2 cores, against runs/validation
# (tools/validation.sh).
#   tools/closing_gate_fit.sh
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
sb=${SB:-build/release/tools/shallowbox}
table=docs/validation/cluster_probe_expansion.csv
[ -f "$table" ] || { echo "tools/closing_gate_fit.sh: $table missing: run tools/cluster_probe.sh expansion first" >&2; exit 2; }
out=runs/closing_gate_fit
rm -rf "$out"
mkdir -p "$out"
against=()
while IFS="|" read -r name _ _; do
  [ -e "runs/validation/$name" ] || { echo "tools/closing_gate_fit.sh: runs/validation/$name missing: run tools/validation.sh first" >&2; exit 2; }
  against+=("runs/validation/$name")
done < <(grep -v -e '^#' -e '^held_062_flat|' tools/validation_scenes.txt)
# The per-run values: each run's probe case's area fraction after the burst.
/usr/bin/python3 tools/plots/probe_run_keys.py "$table" area_fraction_after closing_ready > "$out/run_keys.csv"
gate=(--set lattice.closing_amplitude=0.033 --set lattice.closing_time=200
      --set "lattice.growth_area_fraction=[0.516, 0.565, 0.632, 0.673, 0.735]"
      --set "lattice.growth_share=[0.686, 0.364, 0.104, 0.040, 0.010]")
"$sb" calibrate models/S2_A0.062.toml "${gate[@]}" --set lattice.light_trigger=1e-3 --set lattice.compaction_threshold=0.9 \
  --set lattice.expansion=0.3 --set lattice.excitation_share=0.3 --set lattice.light_kick_expansion=1 \
  --run-keys "$out/run_keys.csv" \
  --against runs/validation/train_062 runs/validation/held_062_h174_10seeds --skip 2000 --periods 100000 --evaluations 200 \
  --statistics mean_period cv mean_peak delta_jump \
  --free light_trigger=1e-5:0.1:log --free compaction_threshold=0.5:0.999 --free expansion=0.02:0.9 \
  --free excitation_share=0.005:1:log --free light_kick_expansion=0:20 --out "$out/calibration" > "$out/calibration.txt"
"$sb" validate "$out/calibration/scene.toml" --skip 2000 --against "${against[@]}" --run-keys "$out/run_keys.csv" \
  --out docs/validation/closing_gate_fit.csv --force > "$out/validation.txt"
tr '\r' '\n' < "$out/calibration.txt" | grep -v '^calibrate' | cat - "$out/validation.txt" > docs/validation/closing_gate_fit.txt
cat docs/validation/closing_gate_fit.txt
