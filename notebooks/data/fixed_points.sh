#!/usr/bin/env bash
# Regenerates the data of notebooks/fixed_points.ipynb (about 10 s on 2 cores):
#   notebooks/data/fixed_points.sh [SHALLOWBOX [OUTDIR]]
# defaults: build/release/tools/shallowbox, build/notebooks/fixed_points.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
sb=${1:-build/release/tools/shallowbox}
out=${2:-build/notebooks/fixed_points}
mkdir -p "$out"
scene=models/S2_A0.062.toml
# E_v(A) of S2's heavy grains, with gravity, every period-1 orbit, both ways from A = 0.062.
"$sb" continue $scene --species heavy --param drive.amplitude --from 0.062 --to 0.004 \
  --out "$out/branch_down.csv" --json > "$out/branch_down.json"
"$sb" continue $scene --species heavy --param drive.amplitude --from 0.062 --to 0.2 \
  --out "$out/branch_up.csv" --json > "$out/branch_up.json"
"$sb" fixed-point $scene --species heavy --no-gravity --json > "$out/fixed_point_no_gravity.json"
# Two-parameter stability diagram: amplitude x heavy restitution.
"$sb" scan $scene --species heavy --param drive.amplitude=0.005:0.2:160 \
  --param species.heavy.restitution=0.5:0.99:100 --out "$out/scan.csv" > /dev/null
echo "fixed_points data in $out"
