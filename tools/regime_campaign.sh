#!/usr/bin/env bash
# The simulator campaign behind docs/REGIME.md: where in the space the paper leaves open does
# the full simulator show the paper's S2 bursts (a PSD(delta) peak near 400 T at A = 0.062,
# none at 0.055)?  Each stage is one `shallowbox sweep` (resumable: rerun this script after a
# kill and finished runs are kept, interrupted ones resume bitwise).  Both cores by default.
#   tools/regime_campaign.sh STAGE...     stages: beta_both beta_split focus ship_amplitude ship_flat
#                                         ship_box frozen_edge frozen_spells heavy_only phase_offset heavy_pairs lid_restitution
#                                         heavy_restitution lid_amplitude s1 (see below), or all
# Results: runs/regime/STAGE/sweep.csv, sweep.json, sweep.png; each run's directory holds its
# observables.h5 (with the cluster diagnostics) and analysis.json.
# Environment: SB (default build/release/tools/shallowbox).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
sb=${SB:-build/release/tools/shallowbox}
out=runs/regime
mkdir -p "$out"
# Bursts measured against the heavy fixed point (docs/analysis.md): one starts when the heavy
# grains' mean horizontal energy exceeds 1 % of their fixed-point vertical energy and ends below
# 0.3 %; closer than 50 T they are one.  The first 2000 T (mixing, first clustering) left out.
levels="--set analysis.burst_reference=fixed_point --set analysis.burst_threshold=0.01
        --set analysis.burst_hysteresis=0.003 --set analysis.burst_min_gap=50 --set analysis.welch_segment=4096
        --skip 2000"
b_H=species.heavy.tangential_restitution
b_L=species.light.tangential_restitution
# The first three stages explored around S2 as it was bundled before the campaign chose the
# regime (commit 9e3a6bb: beta0 = alpha, bowl 1%); the ship_* stages use the bundled scene.
git show 9e3a6bb:models/S2_A0.062.toml > "$out/S2_A0.062_before_campaign.toml"
stage_on() {
  local base=$1 name=$2; shift 2
  echo "== $name"
  "$sb" sweep "$base" $levels "$@" --out "$out/$name" | tee -a "$out/$name.log"
}
stage() { stage_on "$out/S2_A0.062_before_campaign.toml" "$@"; }
ship() { stage_on models/S2_A0.062.toml "$@"; }
for s in "$@"; do
  case "$s" in
    beta_both|all)
      # Both species' beta0 (the sign question) x the bowl's drop (its strength and its
      # normalisation: 0.005 is the paper's "1 %" read at the corner, 0.01 at the side wall).
      stage beta_both --param "$b_H+$b_L=-0.95,-0.8,-0.6,-0.4,-0.2,0,0.3,0.6,0.94" \
        --param box.bowl_drop=0.005,0.01,0.02,0.04 --seeds 1:2 --periods 40000 ;;&
    beta_split|all)
      # The two species' beta0 apart: the heavy grains' sets their lock and bowl drift, the
      # light grains' how hot their gas stays.
      stage beta_split --param "$b_H=-0.5,0,0.3,0.6,0.94" --param "$b_L=-0.9,-0.6,-0.3,0,0.5,0.97" \
        --set box.bowl_drop=0.02 --seeds 1:2 --periods 40000 ;;&
    focus|all)
      # Where the bursts are regular (beta0_H ~ 0.6) the period is the time the bowl takes to
      # gather the heavy grains again: the bowl's strength against the heavy grains' beta0.
      stage focus --param "$b_H=0.45,0.6,0.75" --param box.bowl_drop=0.02,0.04,0.06,0.08 --set "$b_L=-0.3" \
        --seeds 1:2 --periods 40000 ;;&
    ship_amplitude|all)
      # The shipped scene (models/S2_A0.062.toml: beta0_H 0.45, beta0_L -0.3, bowl 0.04, chosen
      # from focus) over the paper's amplitudes, four seeds: a peak at 0.062, none at 0.055?
      ship ship_amplitude --param drive.amplitude=0.05,0.055,0.058,0.062,0.066,0.07,0.075 --seeds 1:4 --periods 40000 ;;&
    ship_flat|all)
      # The same without the bowl: still bursts, less regular (the paper)?
      ship ship_flat --set box.bottom=flat --param drive.amplitude=0.055,0.062 --seeds 1:4 --periods 40000 ;;&
    ship_box|all)
      # The box side: 28.7 sigma is the paper's rho = 0.44 at N = 461; 33 is in ship_amplitude.
      ship ship_box --param box.length_x+box.length_y=28.7,30.8 --seeds 1:2 --periods 40000 ;;&
    frozen_edge|all)
      # The edge of the frozen state (docs/VALIDATION.md): the wait after recompaction grows
      # 15-fold between L_z = 1.76 and 1.74.  How sharp is that edge, and how do the spells
      # spread over seeds?  Five lids between the two, two seeds, 10^5 T each (issue 16).
      ship frozen_edge --param box.height=1.74,1.745,1.75,1.755,1.76 --seeds 1:2 --periods 100000 ;;&
    frozen_spells|all)
      # The frozen spells' statistics (how often a spell starts, how long it lasts) need many
      # spells: ten seeds at three lids, 10^5 T each (~1-1.5 h on 2 cores; issue 16).
      ship frozen_spells --param box.height=1.74,1.75,1.76 --seeds 1:10 --periods 100000 ;;&
    heavy_only|all)
      # Is the frozen state the heavy cluster's own?  The bundled scene without its light
      # grains: does a gathered heavy cluster burst by itself, and does the lid decide (issue 16)?
      ship heavy_only --set species.light.count=0 --param box.height=1.70,1.74,1.76,1.78 --seeds 1:2 --periods 100000 ;;&
    phase_offset|all)
      # What sets the gathered cluster's trigger hazard (docs/VALIDATION.md, "What starts a
      # burst")?  The two species' restitutions move the light and heavy fixed points' impact
      # phases apart or together (maps tier) without touching the lid: the 2 x 2 grid has two
      # cells with the bundled phase offset (0.09 rad) and two far from it (-0.03, 0.21 rad).
      ship phase_offset --param species.heavy.restitution=0.92,0.96 --param species.light.restitution=0.95,0.99 \
        --seeds 1:2 --periods 100000 ;;&
    heavy_pairs|all)
      # The heavy grains' restitution decides (stage phase_offset).  Which of its two roles: the
      # plates' (how fast a heavy grain returns to its fixed point, |lambda| 0.85-0.92) or the
      # heavy-heavy collisions' (how fast neighbours dissipate their relative motion)?  The
      # bundled scene with a heavy-heavy pair override of restitution 0.92 or 0.96 (frictions and
      # beta0 as the species'), each against the heavy species' own 0.92 and 0.96.
      for e_HH in 0.92 0.96; do
        { cat models/S2_A0.062.toml
          printf '\n[[pairs.override]]\nspecies = ["heavy", "heavy"]\nrestitution = %s\n' "$e_HH"
          printf 'tangential_restitution = 0.45\nstatic_friction = 0.1\ndynamic_friction = 0.05\n'
        } > "$out/S2_heavy_pair_$e_HH.toml"
        stage_on "$out/S2_heavy_pair_$e_HH.toml" "heavy_pairs_${e_HH/./}" --param species.heavy.restitution=0.92,0.96 \
          --seeds 1:2 --periods 100000
      done ;;&
    lid_restitution|all)
      # Do the lid and the heavy restitution act on one margin?  A springier heavy species at
      # the lids where the bundled one freezes (L_z = 1.70, 1.74): does it burst again?
      ship lid_restitution --param box.height=1.70,1.74 --param species.heavy.restitution=0.96,0.98 \
        --seeds 1:2 --periods 100000 ;;&
    heavy_restitution|all)
      # How does the plate restitution of the heavy grains set the burst's expansion and the
      # period where the bundled lid keeps the bursts regular?  The bundled scene over alpha_H
      # from frozen (0.92) past the validated range (0.97, 0.98); with stage heavy_pairs, which
      # tells the plates' restitution from the grain-grain one (docs/lattice.md, "Expansion").
      ship heavy_restitution --param species.heavy.restitution=0.92,0.94,0.96,0.97,0.98 --seeds 1:2 --periods 100000 ;;&
    lid_amplitude|all)
      # Does the lid act through the heavy fixed point's multipliers' angle (126.8 deg bundled,
      # 130.0 at L_z = 1.74; the modulus stays 0.884) or through its energy?  The amplitude
      # moves them apart: at L_z = 1.74, A = 0.055 turns the angle back to 122.8 deg (below the
      # bundled scene's) with a lower energy (0.285 against 0.294 and the bundled 0.322
      # m_L (sigma omega)^2); A = 0.07 turns it to 136-138 deg with more energy (issue 16).
      ship lid_amplitude --param box.height=1.74,1.76 --param drive.amplitude=0.055,0.07 --seeds 1:2 --periods 100000 ;;&
    s1|all)
      # The paper's S1 (dense, periodic, flat): 10^5 T, one seed (about an hour on one core).
      echo "== s1"
      "$sb" sweep models/S1.toml $levels --param drive.amplitude=0.15 --seeds 1:1 --periods 100000 \
        --out "$out/s1" | tee -a "$out/s1.log" ;;
    beta_both|beta_split|focus|ship_amplitude|ship_flat|ship_box|frozen_edge|frozen_spells|heavy_only|phase_offset|heavy_pairs|lid_restitution|heavy_restitution|lid_amplitude) ;;
    *) echo "unknown stage $s (stages: beta_both beta_split focus ship_amplitude ship_flat ship_box frozen_edge frozen_spells heavy_only phase_offset heavy_pairs lid_restitution heavy_restitution lid_amplitude s1 all)" >&2; exit 2 ;;
  esac
done
