#!/usr/bin/env bash
# What-if (docs/VALIDATION.md, "The readiness gate"; docs/lattice.md, "Readiness gate"): the
# bundled lattice fit with its triggers gated by the cluster probe's burst share at the
# lattice's own trapped light-grain count N_t, scene by scene, instead of one share per scene
# (tools/probe_scaled_trigger.sh).  The table G(N) per scene is the probe's at N = 5 ... 30
# trapped grains (docs/validation/cluster_probe_table.csv, `tools/cluster_probe.sh table`);
# N_t follows a burst's intake and a closed cluster's release, trap_intake = 0.106 and
# trap_release = 7.8e-4 per period, both measured on train_062 (docs/lattice.md,
# "Dephasing"); both triggers are divided by the bundled scene's G at its 18 trapped grains,
# so that the bundled scene's trigger rate is the fit's.  Nothing is refitted.  Variants:
#   no_edge      every compact site releases its trapped grain (edge_keeps_trapped = false)
#   gate         the edge keeps what the last burst left (edge_keeps_trapped = true)
#   gate_hazard  gate, and the closed cluster's own bursts at the probe's hazard h(N_t)
#                (lattice.readiness_hazard)
# For each scene of docs/VALIDATION.md: `shallowbox lattice` for 8 x 10^5 T
# (runs/readiness_gate/VARIANT/NAME), `analyze --skip 2000`, against the simulator's
# runs/validation/NAME/analysis.json.  Writes docs/validation/readiness_gate.csv (one row per
# variant and scene) and readiness_gate.txt (the RMS errors and slopes), ~8 min on 2 cores.
#   tools/readiness_gate.sh [-jN]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
sb=${SB:-build/release/tools/shallowbox}
jobs=2
[ -n "${1:-}" ] && jobs=${1#-j}
table=docs/validation/cluster_probe_table.csv
[ -f "$table" ] || { echo "tools/readiness_gate.sh: $table missing: run tools/cluster_probe.sh table first" >&2; exit 2; }
light_trigger=9.58e-04  # the bundled fit's (models/S2_A0.062.toml)
impurity_trigger=1e-04  # the default, which the bundled scene keeps
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
rm -rf runs/readiness_gate
mkdir -p runs/readiness_gate
# The scenes: tools/validation_scenes.txt (run|probe case|changes).
grep -v '^#' tools/validation_scenes.txt > "$tmp/scenes"
# Each probe case's table as --set values (trapped|share|hazard per period), and the bundled G(18).
/usr/bin/python3 - "$table" "$tmp" <<'PY'
import bisect, collections, csv, sys
rows = collections.defaultdict(list)
for r in csv.DictReader(open(sys.argv[1])):
    rows[r["case"]].append((float(r["trapped_light"]), float(r["burst_share"]), float(r["hazard[per 1e3 T]"]) / 1000))
for case, v in rows.items():
    v.sort()
    with open("%s/%s.table" % (sys.argv[2], case), "w") as f:
        f.write("|".join(",".join(fmt % x[i] for x in v) for i, fmt in ((0, "%g"), (1, "%.4f"), (2, "%.4g"))) + "\n")
v = sorted(rows["train_062"])
n, g = [x[0] for x in v], [x[1] for x in v]
k = bisect.bisect(n, 18.0)
open(sys.argv[2] + "/ref", "w").write("%.6f\n" % (g[k - 1] + (g[k] - g[k - 1]) * (18.0 - n[k - 1]) / (n[k] - n[k - 1])))
PY
ref=$(cat "$tmp/ref")
for variant in no_edge gate gate_hazard; do
  while IFS= read -r line; do printf '%s|%s\n' "$variant" "$line"; done < "$tmp/scenes"
done > "$tmp/cases"
export sb tmp ref light_trigger impurity_trigger
xargs -P "$jobs" -I{} bash -c '
  IFS="|" read -r variant name probe sets <<< "{}"
  IFS="|" read -r trapped share hazard < "$tmp/$probe.table"
  args=(); for s in $sets; do args+=(--set "$s"); done
  [ "$variant" = no_edge ] || args+=(--set lattice.edge_keeps_trapped=true)
  [ "$variant" = gate_hazard ] && args+=(--set "lattice.readiness_hazard=[$hazard]")
  lt=$(/usr/bin/python3 -c "print($light_trigger / $ref)")
  it=$(/usr/bin/python3 -c "print($impurity_trigger / $ref)")
  mkdir -p "runs/readiness_gate/$variant"
  "$sb" lattice models/S2_A0.062.toml "${args[@]}" --set lattice.trap_intake=0.106 --set lattice.trap_release=7.8e-4 \
    --set "lattice.readiness_trapped=[$trapped]" --set "lattice.readiness_share=[$share]" \
    --set lattice.light_trigger="$lt" --set lattice.impurity_trigger="$it" --periods 800000 \
    --out "runs/readiness_gate/$variant/$name" > /dev/null
  "$sb" analyze "runs/readiness_gate/$variant/$name" --skip 2000 --no-plots --json > "$tmp/$variant.$name.json"
' < "$tmp/cases"
/usr/bin/python3 - "$tmp" > "$tmp/all.csv" 2> "$tmp/summary.txt" <<'PY'
import json, os, sys
sys.path.insert(0, "tools/plots")
from whatif_errors import HeldOut, errors
tmp = sys.argv[1]
print("variant,run,lattice_bursts,lattice_mean_period[T],lattice_cv,sim_bursts,sim_mean_period[T],sim_cv,period_error,cv_error")
fmt = lambda x: "" if x is None else "%.4g" % x
for variant in ("no_edge", "gate", "gate_hazard"):
    summary = HeldOut()
    for line in open(os.path.join(tmp, "scenes")):
        name = line.split("|")[0]
        l = json.load(open(os.path.join(tmp, "%s.%s.json" % (variant, name))))
        s = json.load(open(os.path.join("runs/validation", name, "analysis.json")))
        # Bursting: at least 3 bursts, i.e. a mean period exists (the analysis' own rule).
        lp, lc, sp, sc, e1, e2 = errors(l, s)
        print(",".join([variant, name, str(l.get("bursts", 0)), fmt(lp), fmt(lc), str(s.get("bursts", "")), fmt(sp), fmt(sc),
                        "" if e1 is None else "%.3f" % e1, "" if e2 is None else "%.3f" % e2]))
        if name.startswith("held"):
            summary.add(lp, lc, sp, sc, e1, e2)
    line = "%-12s occurrence %d of %d;" % (variant, summary.occurrence, summary.total)
    for label, (n, p, c, k) in zip(("held-out", "regular (sim CV < 1)"), summary.stats()):
        line += " %s %d: period %.3f, CV %.3f, slope %.2f;" % (label, n, p, c, k)
    print(line.rstrip(";"), file=sys.stderr)
PY
mv "$tmp/all.csv" docs/validation/readiness_gate.csv
mv "$tmp/summary.txt" docs/validation/readiness_gate.txt
column -s, -t < docs/validation/readiness_gate.csv
cat docs/validation/readiness_gate.txt
