#!/usr/bin/env bash
# Data of notebooks/speed_accuracy.ipynb: the ladder of S2 (A/sigma = 0.062), with a short
# simulator run of the same scene as the regularity reference (3000 T, about 5 bursts after the
# skipped tenth; about 5 s):
#   notebooks/data/speed_accuracy.sh [SHALLOWBOX [OUTDIR]]
# For a real reference, pass a long run: ladder models/S2_A0.062.toml --against runs/validation/train_062
# (tools/validation.sh makes it).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
sb=${1:-build/release/tools/shallowbox}
out=${2:-build/notebooks/speed_accuracy}
rm -rf "$out" && mkdir -p "$out"
"$sb" simulate models/S2_A0.062.toml --periods 3000 --out "$out/reference" > /dev/null
"$sb" analyze "$out/reference" --no-plots --surrogates 20 > /dev/null
"$sb" ladder models/S2_A0.062.toml --against "$out/reference" --out "$out/ladder.csv" > "$out/ladder.txt"
echo "speed_accuracy data in $out"
