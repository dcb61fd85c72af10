#!/usr/bin/env bash
# The shape of the waits between bursts, simulator against lattice (docs/VALIDATION.md, "The
# shape of the waits"): the bundled lattice fit on each scene of docs/VALIDATION.md but the flat
# bottom (tools/validation_scenes.txt), 8 x 10^5 T (runs/wait_shape/NAME), and the simulator's run
# (runs/validation/NAME, tools/validation.sh), both analysed with `analyze --skip 2000`; their
# quiet_stretches (quantiles, skewness, the correlation of successive stretches, the expansion's
# spread and its correlation with the stretch after, the bursts' duration) side by side in
# docs/validation/wait_shape.csv (tools/plots/wait_table.py), the correlations across the scenes
# (each tier's CV with its burst-size CV, the probe's spread with the simulator's;
# docs/validation/wait_shape.txt) and docs/figures/wait_shape.png (four
# scenes' distributions: train_062, A 0.055, A 0.066, the 40 x 40 box; every scene's serial
# correlations).  SB_WAIT_SET="KEY=VALUE ..." adds
# --set options to every lattice run (a what-if; then SB_WAIT_TAG=NAME writes
# docs/validation/wait_shape_NAME.csv and no figure).  ~3 min on 2 cores.
#   tools/wait_shape.sh [-jN]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
jobs=2
[ -n "${1:-}" ] && jobs=${1#-j}
extra=${SB_WAIT_SET:-}
tag=${SB_WAIT_TAG:-}
[ -n "$extra" ] && [ -z "$tag" ] && { echo "tools/wait_shape.sh: SB_WAIT_SET needs SB_WAIT_TAG (the what-if's name)" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
out=runs/wait_shape${tag:+_$tag}
tools/lattice_on_scenes.sh "$out" "$jobs" $extra
grep -v -e '^#' -e '^held_062_flat|' tools/validation_scenes.txt > "$tmp/scenes"
pairs=()
while IFS="|" read -r name _ _; do pairs+=("runs/validation/$name=$out/$name"); done < "$tmp/scenes"
csv=docs/validation/wait_shape${tag:+_$tag}.csv
if [ -z "$tag" ]; then
  /usr/bin/python3 tools/plots/wait_table.py --plot "$tmp/figure.png" --show train_062,held_055,held_066,held_062_box40 \
    --probe docs/validation/cluster_probe_expansion.csv "${pairs[@]}" > "$tmp/table.csv" 2> "$tmp/summary.txt"
  mv "$tmp/figure.png" docs/figures/wait_shape.png
  mv "$tmp/summary.txt" docs/validation/wait_shape.txt
else
  /usr/bin/python3 tools/plots/wait_table.py "${pairs[@]}" > "$tmp/table.csv"
fi
mv "$tmp/table.csv" "$csv"
column -s, -t < "$csv"
if [ -z "$tag" ]; then cat docs/validation/wait_shape.txt; fi
