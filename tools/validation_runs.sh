#!/usr/bin/env bash
# The simulator runs behind docs/VALIDATION.md: S2 with tangential restitution beta0 = 0.5
# (the variant that bursts, docs/REPRODUCTION.md) at the two calibration scenes and at
# held-out scenes; each simulated into runs/validation/NAME and analysed.
# About 8 min on one core; two at a time with -j2:   tools/validation_runs.sh [-j2]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
sb=build/release/tools/shallowbox
jobs=1
[ "${1:-}" = -j2 ] && jobs=2
mkdir -p runs/validation
b05="--set species.heavy.tangential_restitution=0.5 --set species.light.tangential_restitution=0.5"
every="--set simulation.snapshot_every=10000 --set simulation.checkpoint_every=10000"
periods=100000
runs=(
  # calibration (training) scenes
  "train_062 models/S2_A0.062.toml $b05"
  "train_055 models/S2_A0.055.toml $b05"
  # held out: other amplitudes, no bowl, other beta0, other impurity supply (light count)
  "held_058 models/S2_A0.062.toml $b05 --set drive.amplitude=0.058"
  "held_066 models/S2_A0.062.toml $b05 --set drive.amplitude=0.066"
  "held_062_flat models/S2_A0.062.toml $b05 --set box.bottom=flat"
  "held_062_beta04 models/S2_A0.062.toml --set species.heavy.tangential_restitution=0.4 --set species.light.tangential_restitution=0.4"
  "held_062_beta06 models/S2_A0.062.toml --set species.heavy.tangential_restitution=0.6 --set species.light.tangential_restitution=0.6"
  "held_062_light200 models/S2_A0.062.toml $b05 --set species.light.count=200"
)
one() {
  set -- $1
  local name=$1; shift
  rm -rf "runs/validation/$name"
  "$sb" simulate "$@" --periods "$periods" $every --out "runs/validation/$name" > "runs/validation/$name.log" 2>&1
  echo "$name: done"
}
export -f one
export sb periods every
printf '%s\n' "${runs[@]}" | xargs -P "$jobs" -I{} bash -c 'one "$@"' _ {}
