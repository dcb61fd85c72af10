#!/usr/bin/env bash
# The figures and tables of docs/REGIME.md from the campaign's results (tools/regime_campaign.sh):
# each stage's sweep.png, its cell table (docs/regime/STAGE.md, mean ± spread over seeds), a
# 2000 T window of representative runs and top views of their last snapshots.  Draws only.
#   tools/regime_figures.sh
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
sb=${SB:-build/release/tools/shallowbox}
py=/usr/bin/python3
in=runs/regime
mkdir -p docs/figures docs/regime
for stage in beta_both beta_split focus ship_amplitude ship_flat ship_box frozen_edge frozen_spells heavy_only phase_offset heavy_pairs_092 heavy_pairs_096 lid_restitution heavy_restitution lid_amplitude s1; do
  [ -f "$in/$stage/sweep.csv" ] || { echo "$stage: not run (tools/regime_campaign.sh $stage)"; continue; }
  cp "$in/$stage/sweep.png" "docs/figures/regime_$stage.png"
  { echo "# Regime campaign, stage $stage"; echo
    echo "From \`$in/$stage/sweep.csv\` (tools/regime_campaign.sh $stage; tools/regime_figures.sh wrote this)."
    echo "Times in T, energies in m_L (sigma omega)^2; mean ± spread (sd) over seeds."; echo
    $py tools/plots/sweep_table.py "$in/$stage"
    # The frozen stages: their spells (gaps over 1500 T between bursts), counted per cell.
    case "$stage" in frozen_*)
      echo; echo "Frozen spells (gaps between bursts longer than 1500 T; tools/plots/spell_table.py):"; echo
      $py tools/plots/spell_table.py "$in/$stage" ;;
    esac; } > "docs/regime/$stage.md"
  echo "$stage: docs/figures/regime_$stage.png, docs/regime/$stage.md"
done
# Representative runs: NAME RUN_DIR (a window of 2000 T after the transient, the last snapshot).
while read -r name dir; do
  [ -f "$dir/analysis.json" ] || continue
  "$sb" plot "$dir" --window 20000:22000 --out "docs/figures/regime_window_$name.png" > /dev/null
  last=$(ls "$dir"/snapshots/snapshot_*.h5 | tail -1)
  "$sb" picture "$last" --out "docs/figures/regime_top_$name.svg" > /dev/null
  echo "$name: docs/figures/regime_window_$name.png, regime_top_$name.svg"
done <<EOF
A0.062 $in/ship_amplitude/cell_0003/seed_1
A0.055 $in/ship_amplitude/cell_0001/seed_1
A0.062_flat $in/ship_flat/cell_0001/seed_1
old_reading $in/beta_both/cell_0033/seed_1
S1 $in/s1/cell_0000/seed_1
EOF
