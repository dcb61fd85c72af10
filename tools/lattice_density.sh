#!/usr/bin/env bash
# The lattice's cluster density after a burst against the simulator's (docs/VALIDATION.md, "The
# lattice's density after a burst"): the bundled lattice fit, unchanged, on each scene of
# docs/VALIDATION.md but the flat bottom (tools/validation_scenes.txt), 8 x 10^5 T
# (runs/lattice_density/NAME), `analyze --skip 2000`; the lattice writes the simulator's cluster
# columns (its area fraction by the simulator's own formula), so both analyses bin the cluster's
# area fraction and the attempts' growth by the time since a burst, and (gas_after_burst) the
# attempt rate and the simulator's light-gas energy E_Lh.  The simulator's runs are re-analysed
# with the same --skip 2000 first (their other statistics do not change).  Writes
# docs/validation/lattice_density.md (tools/plots/density_table.py, every scene) and
# docs/figures/lattice_density.png (four scenes: the two regular training/held-out runs at the
# bundled lid, L_z 1.74 and alpha_H 0.92), against runs/validation/NAME (tools/validation.sh).
# ~3 min on 2 cores.
#   tools/lattice_density.sh [-jN]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
jobs=2
[ -n "${1:-}" ] && jobs=${1#-j}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
tools/lattice_on_scenes.sh runs/lattice_density "$jobs"
grep -v -e '^#' -e '^held_062_flat|' tools/validation_scenes.txt > "$tmp/scenes"
pairs=()
while IFS="|" read -r name _ _; do pairs+=("runs/validation/$name=runs/lattice_density/$name"); done < "$tmp/scenes"
/usr/bin/python3 tools/plots/density_table.py "${pairs[@]}" > "$tmp/table.md"
/usr/bin/python3 tools/plots/density_table.py --plot "$tmp/figure.png" \
  runs/validation/train_062=runs/lattice_density/train_062 runs/validation/held_055=runs/lattice_density/held_055 \
  runs/validation/held_062_h174_10seeds=runs/lattice_density/held_062_h174_10seeds \
  runs/validation/held_062_eH092=runs/lattice_density/held_062_eH092 > /dev/null
mv "$tmp/table.md" docs/validation/lattice_density.md
mv "$tmp/figure.png" docs/figures/lattice_density.png
cat docs/validation/lattice_density.md
