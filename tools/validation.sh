#!/usr/bin/env bash
# docs/VALIDATION.md from scratch: (1) the simulator runs of the bundled S2 (the paper's regime,
# docs/REGIME.md): two training scenes (the bundled A = 0.062, and the same with m_H = 5, for the
# expansion's mass term) and nineteen held-out ones,
# each of 10^5 T (~2-4 min each, ~30 min for all on 2 cores with -j2; extended if shorter), two of
# them (L_z = 1.76 and 1.74, where rare long spells make one run's mean a poor estimate) ensembles
# of ten seeds (~1 h more on 2 cores; the same runs as tools/regime_campaign.sh frozen_spells
# makes, bit for bit: the same scene and seeds); (2) the calibration of the
# lattice model on the two training runs (~1 min); (3) the calibrated lattice carried to every
# run's scene, predicted and compared (docs/validation/validation.csv).  Bursts are measured as the
# scenes' [analysis] says (against the heavy fixed point's vertical energy).
#   tools/validation.sh [-j2]        (SB_VALIDATION_STAGE=simulate: only the simulator runs)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
sb=${SB:-build/release/tools/shallowbox}
jobs=1
[ "${1:-}" = -j2 ] && jobs=2
mkdir -p runs/validation docs/validation
every="--set simulation.snapshot_every=10000 --set simulation.checkpoint_every=10000"
periods=100000
runs=(
  # calibration (training) scenes: the bundled one, and its heavy grains 5 (not 7.8) times the
  # light ones, so that the expansion's two parts (the heavy grains' own, the light kicks') differ
  "train_062 models/S2_A0.062.toml"
  "train_mass5 models/S2_A0.062.toml --set species.heavy.mass=5.0"
  # held out: other amplitudes, no bowl, another heavy beta0, a stronger bowl, fewer light grains
  "held_055 models/S2_A0.055.toml"
  "held_058 models/S2_A0.062.toml --set drive.amplitude=0.058"
  "held_066 models/S2_A0.062.toml --set drive.amplitude=0.066"
  "held_062_flat models/S2_A0.062.toml --set box.bottom=flat"
  "held_062_betaH06 models/S2_A0.062.toml --set species.heavy.tangential_restitution=0.6"
  "held_062_bowl006 models/S2_A0.062.toml --set box.bowl_drop=0.06"
  "held_062_light200 models/S2_A0.062.toml --set species.light.count=200"
  # held out: the lid height, the box size at the same coverage, the light beta0
  "held_062_h170 models/S2_A0.062.toml --set box.height=1.70"
  "held_062_box40 models/S2_A0.062.toml --set box.length_x=40 --set box.length_y=40 --set species.light.count=427 --set species.heavy.count=250"
  "held_062_betaL01 models/S2_A0.062.toml --set species.light.tangential_restitution=-0.1"
  # held out: where between L_z = 1.78 and 1.70 the frozen spells set in (1.76 and 1.74 over ten
  # seeds each, pooled as one row; 1.70 again with another seed), and the mass ratio on both
  # sides of 7.8
  "held_062_h176_10seeds models/S2_A0.062.toml --set box.height=1.76 --seeds 1:10"
  "held_062_h174_10seeds models/S2_A0.062.toml --set box.height=1.74 --seeds 1:10"
  "held_062_h172 models/S2_A0.062.toml --set box.height=1.72"
  "held_062_h170_seed2 models/S2_A0.062.toml --set box.height=1.70 --set simulation.seed=2"
  "held_062_mass4 models/S2_A0.062.toml --set species.heavy.mass=4.0"
  "held_062_mass6 models/S2_A0.062.toml --set species.heavy.mass=6.0"
  "held_062_mass10 models/S2_A0.062.toml --set species.heavy.mass=10.0"
  # held out: the heavy grains' restitution, which decides frozen against regular (docs/VALIDATION.md,
  # "What starts a burst")
  "held_062_eH092 models/S2_A0.062.toml --set species.heavy.restitution=0.92"
  "held_062_eH096 models/S2_A0.062.toml --set species.heavy.restitution=0.96"
)
one() {
  set -- $1
  local name=$1; shift
  if [[ " $* " == *" --seeds "* ]]; then  # an ensemble: rerunning keeps finished seeds, resumes the rest
    "$sb" simulate "$@" --periods "$periods" $every --out "runs/validation/$name" >> "runs/validation/$name.log" 2>&1
    echo "$name: done"
    return
  fi
  if [ -f "runs/validation/$name/summary.json" ]; then  # a shorter run is extended, bitwise as if straight
    "$sb" simulate --resume "runs/validation/$name" --periods "$periods" >> "runs/validation/$name.log" 2>&1
    echo "$name: $periods periods"
    return
  fi
  rm -rf "runs/validation/$name"
  "$sb" simulate "$@" --periods "$periods" $every --out "runs/validation/$name" > "runs/validation/$name.log" 2>&1
  echo "$name: done"
}
export -f one
export sb periods every
printf '%s\n' "${runs[@]}" | xargs -P "$jobs" -I{} bash -c 'one "$@"' _ {}
[ "${SB_VALIDATION_STAGE:-all}" = simulate ] && exit 0

# The fit: five constants against mean period, CV, peak E_Hh and delta jump of both training
# runs (docs/VALIDATION.md); what the model derives from the scene (the bowl's gathering, the
# relaxation, the excitation energy's scale, the light-grain density, the mass ratio's share of
# a light kick) is not fitted.
# Each lattice run is 10^5 T, as `predict` runs it: the lattice's statistics drift with the run
# length (docs/lattice.md).
rm -rf runs/validation/calibration
# The fit starts from fixed round values, not from the bundled scene's [lattice] (which holds the
# last fit's results), so that a rerun gives the same numbers bit for bit.
"$sb" calibrate models/S2_A0.062.toml --set lattice.light_trigger=1e-3 --set lattice.compaction_threshold=0.9 \
  --set lattice.expansion=0.3 --set lattice.excitation_share=0.3 --set lattice.light_kick_expansion=1 \
  --against runs/validation/train_062 runs/validation/train_mass5 --skip 2000 --periods 100000 --evaluations 200 \
  --statistics mean_period cv mean_peak delta_jump \
  --free light_trigger=1e-5:0.1:log --free compaction_threshold=0.5:0.999 --free expansion=0.02:0.9 \
  --free excitation_share=0.005:1:log --free light_kick_expansion=0:20 --bootstrap 4 --out runs/validation/calibration | tee docs/validation/calibration.txt
cp runs/validation/calibration/calibration.json docs/validation/calibration.json

against=(runs/validation/train_062 runs/validation/train_mass5 runs/validation/held_055 runs/validation/held_058 runs/validation/held_066
         runs/validation/held_062_flat runs/validation/held_062_betaH06 runs/validation/held_062_bowl006
         runs/validation/held_062_light200 runs/validation/held_062_h170
         runs/validation/held_062_box40 runs/validation/held_062_betaL01
         runs/validation/held_062_h176_10seeds runs/validation/held_062_h174_10seeds runs/validation/held_062_h172
         runs/validation/held_062_h170_seed2 runs/validation/held_062_mass4 runs/validation/held_062_mass6
         runs/validation/held_062_mass10 runs/validation/held_062_eH092 runs/validation/held_062_eH096)
"$sb" validate runs/validation/calibration/scene.toml --skip 2000 --against "${against[@]}" --out docs/validation/validation.csv \
  --write-scene docs/validation/validated_scene.toml --force | tee docs/validation/validation.txt
