#!/usr/bin/env bash
# The simulator runs behind docs/VALIDATION.md's "what the model misses": where between
# L_z = 1.78 (regular bursts) and 1.70 (regular trains between frozen spells) the frozen spells
# set in, whether L_z = 1.70's spells come back with another seed, and how the period follows the
# mass ratio (the lattice's bowl drift does not depend on it; the simulator's recompaction does).
# Each run is the bundled S2 with one key changed, 10^5 T, ~2-4 min; extended if shorter,
# bitwise as if straight.  Outputs: runs/intermittency/NAME/ (not in git).
#   tools/intermittency_campaign.sh [-j2]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
sb=${SB:-build/release/tools/shallowbox}
jobs=1
[ "${1:-}" = -j2 ] && jobs=2
mkdir -p runs/intermittency
every="--set simulation.snapshot_every=10000 --set simulation.checkpoint_every=10000"
periods=100000
runs=(
  "h172 models/S2_A0.062.toml --set box.height=1.72"
  "h174 models/S2_A0.062.toml --set box.height=1.74"
  "h176 models/S2_A0.062.toml --set box.height=1.76"
  "h170_seed2 models/S2_A0.062.toml --set box.height=1.70 --set simulation.seed=2"
  "mass4 models/S2_A0.062.toml --set species.heavy.mass=4.0"
  "mass6 models/S2_A0.062.toml --set species.heavy.mass=6.0"
  "mass10 models/S2_A0.062.toml --set species.heavy.mass=10.0"
)
one() {
  set -- $1
  local name=$1; shift
  if [ -f "runs/intermittency/$name/summary.json" ]; then
    "$sb" simulate --resume "runs/intermittency/$name" --periods "$periods" >> "runs/intermittency/$name.log" 2>&1
    echo "$name: $periods periods"
    return
  fi
  rm -rf "runs/intermittency/$name"
  "$sb" simulate "$@" --periods "$periods" $every --out "runs/intermittency/$name" > "runs/intermittency/$name.log" 2>&1
  echo "$name: done"
}
export -f one
export sb periods every
printf '%s\n' "${runs[@]}" | xargs -P "$jobs" -I{} bash -c 'one "$@"' _ {}
