#!/usr/bin/env bash
# Data of notebooks/validation.ipynb: the held-out validation's table and validated scene as
# tools/validation.sh wrote them (docs/validation/), and each run's scene physics from the
# validated scene's [[lattice.validation]] records, as `shallowbox keys`-named JSON:
#   notebooks/data/validation.sh [SHALLOWBOX [OUTDIR]]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
sb=${1:-build/release/tools/shallowbox}
out=${2:-build/notebooks/validation}
rm -rf "$out" && mkdir -p "$out"
cp docs/validation/validation.csv "$out/validation.csv"
"$sb" check docs/validation/validated_scene.toml > "$out/validated_scene.toml"
echo "validation data in $out"
