#!/usr/bin/env bash
# Data of notebooks/paper_figures.ipynb: S2 at A/sigma = 0.062 and 0.055 (bowl bottom), each
# simulated and analysed.  Short by default (the test command: 3000 T each, ~10 s); the
# reproduction of docs/REPRODUCTION.md uses tools/reproduce_paper.sh (40000 T each) and
# points the notebook at its runs: SHALLOWBOX_NOTEBOOK_DATA=runs.
#   notebooks/data/paper_figures.sh [SHALLOWBOX [OUTDIR [PERIODS]]]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
sb=${1:-build/release/tools/shallowbox}
out=${2:-build/notebooks/paper_figures}
periods=${3:-3000}
rm -rf "$out" && mkdir -p "$out"
for a in 062 055; do
  "$sb" simulate models/S2_A0.$a.toml --periods "$periods" --set simulation.snapshot_every=500 \
    --set simulation.checkpoint_every=1000 --out "$out/s2_${a}_bowl" > /dev/null
  "$sb" analyze "$out/s2_${a}_bowl" --no-plots --surrogates 50 > /dev/null
done
echo "paper_figures data in $out"
