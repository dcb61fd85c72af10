#!/usr/bin/env bash
# The lattice beside every simulator run of docs/VALIDATION.md but the flat bottom
# (tools/validation_scenes.txt): models/S2_A0.062.toml with the run's changes and any KEY=VALUE
# given, 8 x 10^5 T into OUT/NAME, `analyze --skip 2000`; then the simulator's runs
# (runs/validation/NAME, tools/validation.sh) analysed afresh with the same --skip, so that their
# analysis.json has what this shallowbox measures.  Shared by tools/lattice_density.sh and
# tools/wait_shape.sh; prints nothing on success.
#   tools/lattice_on_scenes.sh OUT JOBS [KEY=VALUE ...]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
[ $# -ge 2 ] || { echo "usage: tools/lattice_on_scenes.sh OUT JOBS [KEY=VALUE ...]" >&2; exit 2; }
sb=${SB:-build/release/tools/shallowbox}
out=$1
jobs=$2
shift 2
extra="$*"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
grep -v -e '^#' -e '^held_062_flat|' tools/validation_scenes.txt > "$tmp/scenes"  # the flat bottom never bursts
while IFS="|" read -r name _ _; do
  [ -f "runs/validation/$name/scene.toml" ] || [ -f "runs/validation/$name/ensemble.json" ] ||
    { echo "tools/lattice_on_scenes.sh: runs/validation/$name missing: run tools/validation.sh first" >&2; exit 2; }
done < "$tmp/scenes"
rm -rf "$out"
mkdir -p "$out"
export sb extra out
xargs -P "$jobs" -I{} bash -c '
  IFS="|" read -r name probe sets <<< "{}"
  args=(); for s in $sets $extra; do args+=(--set "$s"); done
  "$sb" lattice models/S2_A0.062.toml "${args[@]}" --periods 800000 --out "$out/$name" > /dev/null
  "$sb" analyze "$out/$name" --skip 2000 --no-plots > /dev/null
' < "$tmp/scenes"
cut -d"|" -f1 "$tmp/scenes" | xargs -P "$jobs" -I{} "$sb" analyze "runs/validation/{}" --skip 2000 --no-plots > /dev/null
