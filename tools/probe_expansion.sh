#!/usr/bin/env bash
# What-if (docs/VALIDATION.md, "The burst's expansion from the prepared cluster"): the bundled
# lattice fit with its burst expansion taken from the cluster probe instead of its mass-ratio
# form.  The probe (`tools/cluster_probe.sh expansion`, docs/validation/cluster_probe_expansion.csv:
# 25 trapped light grains, 200 trials, each burst followed 300 T) gives each scene's expansion
# x = ln(delta_max^2/delta_0^2) from one prepared state; the lattice's log expansion
# ln(1/(1 - e)) is set to L_b x / x_b, L_b = 0.552 the bundled fit's at the bundled mass
# (-ln(1 - 0.213) + 2.75 m_L/(m_L + m_H)) and x_b the probe's bundled value, so that the bundled
# scene is the fit's (light_kick_expansion = 0: the mass ratio enters through the probe).
# Nothing is refitted.  For each scene of docs/VALIDATION.md (but the flat bottom):
# `shallowbox lattice` for 8 x 10^5 T (runs/probe_expansion/NAME), `analyze --skip 2000`,
# against runs/validation/NAME/analysis.json.  Writes docs/validation/probe_expansion.csv and
# probe_expansion.txt (the RMS errors and slopes), ~3 min on 2 cores.
#   tools/probe_expansion.sh [-jN]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
jobs=2
[ -n "${1:-}" ] && jobs=${1#-j}
table=docs/validation/cluster_probe_expansion.csv
[ -f "$table" ] || { echo "tools/probe_expansion.sh: $table missing: run tools/cluster_probe.sh expansion first" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# Each scene's lattice expansion e = 1 - exp(-L_b x / x_b), as per-run values; then the lattice
# on every scene with it (light_kick_expansion = 0: the mass ratio enters through the probe).
/usr/bin/python3 tools/plots/probe_run_keys.py "$table" expansion expansion --scaled-expansion > "$tmp/run_keys.csv"
tools/lattice_on_scenes.sh runs/probe_expansion "$jobs" --run-keys "$tmp/run_keys.csv" lattice.light_kick_expansion=0
grep -v -e '^#' -e '^held_062_flat|' tools/validation_scenes.txt > "$tmp/scenes"
/usr/bin/python3 - "$tmp" "$table" > "$tmp/all.csv" 2> "$tmp/summary.txt" <<'PY'
import csv, json, os, sys
sys.path.insert(0, "tools/plots")
from whatif_errors import HeldOut, errors
tmp = sys.argv[1]
probe = {r["case"]: r["expansion"] for r in csv.DictReader(open(sys.argv[2])) if r["expansion"]}
case = {l.split("|")[0]: l.split("|")[1] for l in open("tools/validation_scenes.txt") if not l.startswith("#")}
e_of = {l.split(",")[0]: l.strip().split(",")[1] for l in open(os.path.join(tmp, "run_keys.csv"))
        if not l.startswith("#") and not l.startswith("run,")}
print("run,probe_expansion,lattice_expansion,lattice_bursts,lattice_mean_period[T],lattice_cv,sim_mean_period[T],sim_cv,"
      "period_error,cv_error")
fmt = lambda x: "" if x is None else "%.4g" % x
summary = HeldOut()
for line in open(os.path.join(tmp, "scenes")):
    name = line.split("|")[0]
    e, x = e_of[name], "%.4f" % float(probe[case[name]])
    l = json.load(open(os.path.join("runs/probe_expansion", name, "analysis.json")))
    s = json.load(open(os.path.join("runs/validation", name, "analysis.json")))
    lp, lc, sp, sc, e1, e2 = errors(l, s)
    if name.startswith("held"):
        summary.add(lp, lc, sp, sc, e1, e2)
    print(",".join([name, x, e, str(l.get("bursts", 0)), fmt(lp), fmt(lc), fmt(sp), fmt(sc),
                    "" if e1 is None else "%.3f" % e1, "" if e2 is None else "%.3f" % e2]))
for label, (n, p, c, k) in zip(("held-out that burst", "regular (sim CV < 1)"), summary.stats()):
    print("%s %d: period %.3f, CV %.3f, slope %.2f" % (label, n, p, c, k), file=sys.stderr)
PY
mv "$tmp/all.csv" docs/validation/probe_expansion.csv
mv "$tmp/summary.txt" docs/validation/probe_expansion.txt
column -s, -t < docs/validation/probe_expansion.csv
cat docs/validation/probe_expansion.txt
