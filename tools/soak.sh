#!/usr/bin/env bash
# The long soak of docs/RELIABILITY.md: S2 and S1 until each has done at least 10^9 events,
# side by side on two cores, then the verdict: the run ended normally (an event in the past
# stops it with "engine inconsistency"), summary.json counts zero overlaps (pairs, grain-plate,
# grain-wall: checked at the end and in every checkpoint restored) and the events reached.
# About 15 min on 2 cores.  Results in runs/soak/{s2,s1}.
#   tools/soak.sh
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
sb=${SB:-build/release/tools/shallowbox}
mkdir -p runs/soak
every="--set simulation.snapshot_every=100000 --set simulation.checkpoint_every=10000"
# ~1540 events per period for S2 in its burst regime, ~14 000 for S1 once its cluster has formed.
"$sb" simulate models/S2_A0.062.toml --periods 660000 $every --out runs/soak/s2 > runs/soak/s2.log 2>&1 &
s2=$!
"$sb" simulate models/S1.toml --periods 75000 $every --out runs/soak/s1 > runs/soak/s1.log 2>&1 &
s1=$!
status=0
for pair in "s2 $s2" "s1 $s1"; do
  set -- $pair
  if wait "$2"; then rc=0; else rc=$?; fi
  /usr/bin/python3 - "$1" "$rc" <<'PY' || status=1
import json, sys
name, rc = sys.argv[1], int(sys.argv[2])
s = json.load(open(f"runs/soak/{name}/summary.json")) if rc == 0 else {}
ok = rc == 0 and s["overlaps"] == 0 and s["events"] >= 10**9
print(f"{name}: exit {rc}, {s.get('periods')} periods, {s.get('events')} events, {s.get('overlaps')} overlaps, "
      f"{s.get('wall_seconds', 0):.0f} s: {'sound' if ok else 'FAILED'}")
sys.exit(0 if ok else 1)
PY
done
exit $status
