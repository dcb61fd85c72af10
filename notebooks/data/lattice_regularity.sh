#!/usr/bin/env bash
# Regenerates the data of notebooks/lattice_regularity.ipynb (about 10 s on 2 cores):
#   notebooks/data/lattice_regularity.sh [SHALLOWBOX [OUTDIR]]
# defaults: build/release/tools/shallowbox, build/notebooks/lattice_regularity.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
sb=${1:-build/release/tools/shallowbox}
out=${2:-build/notebooks/lattice_regularity}
rm -rf "$out" && mkdir -p "$out"
# The lattice-only scene (every model parameter explicit, none derived from the bowl) at the
# S2 cluster size: the model on its own, its regimes as functions of its parameters.
scene="models/lattice/cluster_only.toml --set lattice.sites=170"
# Phase diagram of burst regularity: impurity fraction x edge/impurity trigger rate.
"$sb" lattice-scan $scene --param lattice.impurity_fraction=0:0.45:10 --param lattice.edge_trigger=1e-5:1e-3:10:log \
  --periods 60000 --out "$out/scan_triggers.csv" > /dev/null
# ... and impurity fraction x recompression rate.
"$sb" lattice-scan $scene --param lattice.impurity_fraction=0:0.45:10 --param lattice.recompression_rate=0.002:0.02:10 \
  --periods 60000 --out "$out/scan_recompression.csv" > /dev/null
# A regular and an irregular example.
"$sb" lattice $scene --periods 20000 --set lattice.impurity_fraction=0 --set lattice.edge_trigger=1e-3 \
  --set lattice.compaction_width=0.01 --out "$out/regular" > /dev/null
"$sb" lattice $scene --periods 20000 --set lattice.impurity_fraction=0.3 --set lattice.edge_trigger=3e-5 \
  --set lattice.impurity_trigger=3e-5 --out "$out/irregular" > /dev/null
echo "lattice_regularity data in $out"
