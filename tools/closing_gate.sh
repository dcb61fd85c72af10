#!/usr/bin/env bash
# What-if (docs/VALIDATION.md, "The closing gate"; docs/lattice.md, "Closing gate"): the bundled
# lattice fit with every trigger also multiplied by G(psi), the simulator's attempt growth at the
# cluster's area fraction psi.  psi starts, when the lattice's cluster is compact again after a
# burst, at the cluster probe's area fraction 300 T after its burst (`shallowbox probe --follow
# 300`, docs/validation/cluster_probe_expansion.csv: area_fraction_after, scene by scene), and
# closes as psi_ready + 0.033 ln(1 + tau / 200 T).  The growth table and the closing law are
# measured on the two training runs only, train_062 and held_062_h174_10seeds (which becomes the
# second training run here): their attempts' growth 400 T and more after a burst, pooled by the
# cluster's area fraction (0.516: 0.686, 0.565: 0.364, 0.632: 0.104, 0.673: 0.040, 0.735: 0.010),
# and L_z 1.74's closing from 300-400 T to 5000+ T after a burst.  Both triggers are divided by
# G(0.498) = 0.686, the bundled scene's at its probe value, so that the bundled scene's trigger
# rate is the fit's.  Nothing else is refitted.  For each scene of docs/VALIDATION.md but the
# flat bottom: `shallowbox lattice` 8 x 10^5 T (runs/closing_gate/NAME), `analyze --skip 2000`,
# against runs/validation/NAME/analysis.json.  Writes docs/validation/closing_gate.csv and
# closing_gate.txt (the RMS errors and slopes over the held-out scenes), ~3 min on 2 cores.
#   tools/closing_gate.sh [-jN]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
jobs=2
[ -n "${1:-}" ] && jobs=${1#-j}
table=docs/validation/cluster_probe_expansion.csv
[ -f "$table" ] || { echo "tools/closing_gate.sh: $table missing: run tools/cluster_probe.sh expansion first" >&2; exit 2; }
light_trigger=9.58e-04  # the bundled fit's (models/S2_A0.062.toml)
impurity_trigger=1e-04  # the default, which the bundled scene keeps
g_bundled=${SB_CLOSING_NORM:-1}  # the triggers are attempts, G their growth (below)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# Each scene's closing_ready (the probe's area fraction after its burst) as per-run values; then
# the lattice on every scene with the gate.
/usr/bin/python3 tools/plots/probe_run_keys.py "$table" area_fraction_after closing_ready > "$tmp/run_keys.csv"
lt=$(/usr/bin/python3 -c "print('%.6g' % ($light_trigger / $g_bundled))")
it=$(/usr/bin/python3 -c "print('%.6g' % ($impurity_trigger / $g_bundled))")
tools/lattice_on_scenes.sh runs/closing_gate "$jobs" --run-keys "$tmp/run_keys.csv" \
  "lattice.growth_area_fraction=[0.516,0.565,0.632,0.673,0.735]" "lattice.growth_share=[0.686,0.364,0.104,0.040,0.010]" \
  lattice.closing_amplitude=0.033 lattice.closing_time=200 lattice.light_trigger="$lt" lattice.impurity_trigger="$it"
grep -v -e '^#' -e '^held_062_flat|' tools/validation_scenes.txt > "$tmp/scenes"
/usr/bin/python3 - "$tmp" > "$tmp/all.csv" 2> "$tmp/summary.txt" <<'PY'
import json, os, sys
sys.path.insert(0, "tools/plots")
from whatif_errors import HeldOut, errors
tmp = sys.argv[1]
psi_of = {l.split(",")[0]: l.strip().split(",")[1] for l in open(os.path.join(tmp, "run_keys.csv"))
          if not l.startswith("#") and not l.startswith("run,")}
training = ("train_062", "held_062_h174_10seeds")
print("run,role,probe_area_fraction_after,lattice_bursts,lattice_mean_period[T],lattice_cv,sim_mean_period[T],sim_cv,"
      "period_error,cv_error")
fmt = lambda x: "" if x is None else "%.4g" % x
summary = HeldOut()
for line in open(os.path.join(tmp, "scenes")):
    name = line.split("|")[0]
    psi = psi_of[name]
    l = json.load(open(os.path.join("runs/closing_gate", name, "analysis.json")))
    s = json.load(open(os.path.join("runs/validation", name, "analysis.json")))
    lp, lc, sp, sc, e1, e2 = errors(l, s)
    role = "training" if name in training else "held-out"
    if role == "held-out":
        summary.add(lp, lc, sp, sc, e1, e2)
    print(",".join([name, role, psi, str(l.get("bursts", 0)), fmt(lp), fmt(lc), fmt(sp), fmt(sc),
                    "" if e1 is None else "%.3f" % e1, "" if e2 is None else "%.3f" % e2]))
print("occurrence right in %d of %d held-out runs" % (summary.occurrence, summary.total), file=sys.stderr)
for label, (n, p, c, k) in zip(("held-out that burst", "regular (sim CV < 1)"), summary.stats()):
    print("%s %d: period RMS %.3f, CV RMS %.3f, slope %.2f" % (label, n, p, c, k), file=sys.stderr)
PY
mv "$tmp/all.csv" docs/validation/closing_gate.csv
mv "$tmp/summary.txt" docs/validation/closing_gate.txt
column -s, -t < docs/validation/closing_gate.csv
cat docs/validation/closing_gate.txt
