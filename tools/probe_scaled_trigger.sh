#!/usr/bin/env bash
# What-if (docs/VALIDATION.md, "The cluster probe"): the bundled lattice fit with both its
# triggers (the light grains' at the edge, light_trigger, and the impurities', impurity_trigger)
# scaled, scene by scene, by the cluster probe's readiness relative to the bundled
# scene's, r = share(scene) / share(bundled), both at 15 trapped light grains (200 trials, seed
# 1, spacing 1.05 sigma: derived from the scene alone, no simulator run of it).  A trigger the
# closed cluster would not grow is a trigger that does not count.  For each held-out scene of
# docs/VALIDATION.md (but the flat bottom, which never recompacts): the probe, then
# `shallowbox lattice models/S2_A0.062.toml` with the scene's changes and both triggers x r
# for 8 x 10^5 T (runs/probe_trigger/NAME), `analyze --skip 2000`, and the simulator's mean
# period and CV from runs/validation/NAME/analysis.json when present.  Not adopted: the bundled
# scenes keep tools/validation.sh's fit.  Writes docs/validation/probe_scaled_trigger.csv
# (~8 min on 2 cores).
#   tools/probe_scaled_trigger.sh [-jN]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
sb=${SB:-build/release/tools/shallowbox}
jobs=2
[ -n "${1:-}" ] && jobs=${1#-j}
out=docs/validation/probe_scaled_trigger.csv
light_trigger=9.58e-04    # the bundled fit's (models/S2_A0.062.toml)
impurity_trigger=1e-04    # the default, which the bundled scene keeps
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
rm -rf runs/probe_trigger
mkdir -p runs/probe_trigger
# The scenes of tools/validation_scenes.txt but the flat bottom, as run|changes.
grep -v -e '^#' -e '^held_062_flat|' tools/validation_scenes.txt | cut -d'|' -f1,3 > "$tmp/cases"
# Each case on one core (the probe runs its trials on every core otherwise): -jN cases at a time.
export OMP_NUM_THREADS=1
export sb tmp
# 1. The probe on every scene (15 trapped light grains; the light-grain count does not enter it).
xargs -P "$jobs" -I{} bash -c '
  IFS="|" read -r name sets <<< "{}"
  args=(); for s in $sets; do args+=(--set "$s"); done
  "$sb" probe models/S2_A0.062.toml "${args[@]}" --trapped 15 --trials 200 --seed 1 --json --quiet > "$tmp/$name.probe.json"
' < "$tmp/cases"
ref=$(/usr/bin/python3 -c "import json; print(json.load(open('$tmp/train_062.probe.json'))['burst_share'])")
# 2. The lattice with the scaled trigger, and its analysis.
export ref light_trigger impurity_trigger
xargs -P "$jobs" -I{} bash -c '
  IFS="|" read -r name sets <<< "{}"
  share=$(/usr/bin/python3 -c "import json; print(json.load(open(\"$tmp/$name.probe.json\"))[\"burst_share\"])")
  trigger=$(/usr/bin/python3 -c "print($light_trigger * $share / $ref)")
  impurity=$(/usr/bin/python3 -c "print($impurity_trigger * $share / $ref)")
  args=(); for s in $sets; do args+=(--set "$s"); done
  "$sb" lattice models/S2_A0.062.toml "${args[@]}" --set lattice.light_trigger="$trigger" \
    --set lattice.impurity_trigger="$impurity" --periods 800000 \
    --out "runs/probe_trigger/$name" > /dev/null
  "$sb" analyze "runs/probe_trigger/$name" --skip 2000 --no-plots --json > "$tmp/$name.lattice.json"
' < "$tmp/cases"
# 3. The table.
/usr/bin/python3 - "$tmp" "$ref" > "$tmp/all.csv" <<'PY'
import json, os, sys
tmp, ref = sys.argv[1], float(sys.argv[2])
print("run,probe_burst_share,probe_burst_share_error,trigger_scale,lattice_bursts,lattice_mean_period[T],lattice_cv,"
      "sim_mean_period[T],sim_cv,period_error,cv_error")
for line in open(os.path.join(tmp, "cases")):
    name = line.split("|")[0]
    p = json.load(open(os.path.join(tmp, name + ".probe.json")))
    l = json.load(open(os.path.join(tmp, name + ".lattice.json")))
    sim_period = sim_cv = None
    path = os.path.join("runs/validation", name, "analysis.json")
    if os.path.exists(path):
        s = json.load(open(path))
        sim_period, sim_cv = s.get("mean_period"), s.get("cv")
    lp, lc = l.get("mean_period"), l.get("cv")
    err = lambda a, b: "" if a is None or b is None else "%.3f" % ((a - b) / b)
    fmt = lambda x: "" if x is None else "%.4g" % x
    print(",".join([name, "%.4f" % p["burst_share"], "%.4f" % p["burst_share_error"], "%.4f" % (p["burst_share"] / ref),
                    str(l.get("bursts", "")), fmt(lp), fmt(lc), fmt(sim_period), fmt(sim_cv), err(lp, sim_period), err(lc, sim_cv)]))
PY
mv "$tmp/all.csv" "$out"
column -s, -t < "$out"
