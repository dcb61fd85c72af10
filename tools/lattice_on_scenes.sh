#!/usr/bin/env bash
# The lattice beside every simulator run of docs/VALIDATION.md but the flat bottom
# (tools/validation_scenes.txt): models/S2_A0.062.toml with the run's changes, the run's row of a
# per-run values file (--run-keys FILE: CSV `run,KEY,...` as calibrate and validate read it,
# docs/calibration.md; each KEY set as lattice.KEY) and any KEY=VALUE given, 8 x 10^5 T into
# OUT/NAME, `analyze --skip 2000` (OUT/NAME/analysis.json); then the simulator's runs
# (runs/validation/NAME, tools/validation.sh) analysed afresh with the same --skip, so that their
# analysis.json has what this shallowbox measures.  Shared by tools/lattice_density.sh,
# tools/wait_shape.sh, tools/closing_gate.sh and tools/probe_expansion.sh; prints nothing on
# success.
#   tools/lattice_on_scenes.sh OUT JOBS [--run-keys FILE] [KEY=VALUE ...]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
usage="usage: tools/lattice_on_scenes.sh OUT JOBS [--run-keys FILE] [KEY=VALUE ...]"
[ $# -ge 2 ] || { echo "$usage" >&2; exit 2; }
sb=${SB:-build/release/tools/shallowbox}
out=$1
jobs=$2
shift 2
keys=
if [ "${1:-}" = --run-keys ]; then
  [ $# -ge 2 ] || { echo "$usage" >&2; exit 2; }
  keys=$2
  shift 2
fi
extra="$*"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
grep -v -e '^#' -e '^held_062_flat|' tools/validation_scenes.txt > "$tmp/scenes"  # the flat bottom never bursts
while IFS="|" read -r name _ _; do
  [ -f "runs/validation/$name/scene.toml" ] || [ -f "runs/validation/$name/ensemble.json" ] ||
    { echo "tools/lattice_on_scenes.sh: runs/validation/$name missing: run tools/validation.sh first" >&2; exit 2; }
done < "$tmp/scenes"
# Each run's per-run values as KEY=VALUE words (tmp/NAME.keys; empty without a file).
/usr/bin/python3 - "$tmp" "$keys" <<'PY'
import csv, sys
tmp, keys = sys.argv[1], sys.argv[2]
rows = {}
if keys:
    lines = [l for l in open(keys) if l.strip() and not l.startswith("#")]
    for r in csv.DictReader(lines):
        rows[r["run"]] = " ".join("%s=%s" % (k if k.startswith("lattice.") else "lattice." + k, v.strip())
                                  for k, v in r.items() if k != "run")
for line in open(tmp + "/scenes"):
    name = line.split("|")[0]
    if keys and name not in rows:
        sys.exit("tools/lattice_on_scenes.sh: %s has no row for %s" % (keys, name))
    open("%s/%s.keys" % (tmp, name), "w").write(rows.get(name, "") + "\n")
PY
rm -rf "$out"
mkdir -p "$out"
export sb extra out tmp
xargs -P "$jobs" -I{} bash -c '
  IFS="|" read -r name probe sets <<< "{}"
  read -r given < "$tmp/$name.keys" || true
  args=(); for s in $sets $given $extra; do args+=(--set "$s"); done
  "$sb" lattice models/S2_A0.062.toml "${args[@]}" --periods 800000 --out "$out/$name" > /dev/null
  "$sb" analyze "$out/$name" --skip 2000 --no-plots > /dev/null
' < "$tmp/scenes"
cut -d"|" -f1 "$tmp/scenes" | xargs -P "$jobs" -I{} "$sb" analyze "runs/validation/{}" --skip 2000 --no-plots > /dev/null
