#!/usr/bin/env bash
# The runs behind docs/REPRODUCTION.md: the bundled S2 (docs/REGIME.md) at both amplitudes with
# and without the bowl, at the paper's packing fraction, with the paper's literal 1% bowl, with
# the old reading beta0 = alpha, with the other collapse rule; and S1; each simulated and
# analysed into runs/NAME (observables.h5, snapshots/, analysis.json, PNGs) with the scenes'
# own [analysis] levels (bursts against the heavy fixed point).
# About 12 min on one core (each S2 of 20 000 T ~1 min, S1 ~5 min); two at a time with -j2:
#   tools/reproduce_paper.sh [-j2]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
sb=${SB:-build/release/tools/shallowbox}
jobs=1
[ "${1:-}" = -j2 ] && jobs=2
mkdir -p runs
every="--set simulation.snapshot_every=2000 --set simulation.checkpoint_every=2000"
runs=(
  "s2_062_bowl models/S2_A0.062.toml --periods 20000 $every"
  "s2_055_bowl models/S2_A0.055.toml --periods 20000 $every"
  "s2_062_flat models/S2_A0.062.toml --periods 20000 --set box.bottom=flat $every"
  "s2_055_flat models/S2_A0.055.toml --periods 20000 --set box.bottom=flat $every"
  "s2_062_rho044 models/S2_A0.062.toml --periods 20000 --set box.length_x=28.69 --set box.length_y=28.69 $every"
  "s2_062_bowl1pc models/S2_A0.062.toml --periods 20000 --set box.bowl_drop=0.01 $every"
  "s2_062_beta_alpha models/S2_A0.062.toml --periods 20000 --set species.heavy.tangential_restitution=0.94 --set species.light.tangential_restitution=0.97 $every"
  "s2_062_cutoff models/S2_A0.062.toml --periods 20000 --set collapse.model=restitution_cutoff $every"
  "s1 models/S1.toml --periods 10000 --set simulation.snapshot_every=1000 --set simulation.checkpoint_every=1000"
)
one() {
  set -- $1
  local name=$1; shift
  rm -rf "runs/$name"
  "$sb" simulate "$@" --out "runs/$name" > "runs/$name.log"
  # The scene's [analysis] levels; the mixing transient (first 2000 T) left out.
  "$sb" analyze "runs/$name" --skip 2000 > "runs/$name.analysis.txt"
  echo "$name: $(head -1 "runs/$name.analysis.txt")"
}
export -f one
export sb
printf '%s\n' "${runs[@]}" | xargs -P "$jobs" -I{} bash -c 'one "$@"' _ {}
