#!/usr/bin/env bash
# What decides when the next burst comes (docs/VALIDATION.md, "What the next burst's time is
# stored in"): the bundled S2 scene at A = 0.055, 0.062 and 0.066 (seed 7, 20 000 T, a snapshot
# every 5 T; the six runs with the three below take ~4.5 GB), then tools/plots/branch_bursts.py
# branches six copies of the state 150 T after each of the bursts 4-19 (50, 300 and 400 T too at
# A = 0.055; the unedited and the scattered light gas in the 6 % bowl and the 40 x 40 box too) and
# edits them.
# Writes docs/validation/branch_bursts.csv (every branch), branch_bursts.txt (the summary) and
# branch_states.csv (the edited branch points' light gas), and
# docs/validation/regathering.txt (tools/plots/regathering.py on the three parents and on three more
# runs: the 40 x 40 box, the 6 % bowl, 200 light grains).
# ~35 min on 2 cores; rerunning resumes the parents and redoes the branches.
#   tools/branch_experiment.sh [OUT (runs/branch)] [JOBS (2)]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
sb=${SB:-build/release/tools/shallowbox}
out=${1:-runs/branch}
jobs=${2:-2}
py=/usr/bin/python3
mkdir -p "$out"
export sb out
printf '%s\n' 0.055 0.062 0.066 | xargs -P "$jobs" -I@ bash -c '
  d=$out/A@
  if [ -f "$d/checkpoint.bin" ]; then "$sb" simulate --resume "$d" --periods 20000 > /dev/null
  else rm -rf "$d"; "$sb" simulate models/S2_A0.062.toml --set drive.amplitude=@ --set simulation.seed=7 \
         --set simulation.snapshot_every=5 --set simulation.checkpoint_every=5000 --periods 20000 --out "$d" > /dev/null; fi
  "$sb" analyze "$d" --skip 2000 --no-plots > /dev/null'
# Three more parents, for how the cluster and the light gas regather where the box, the bowl or the
# light-grain count differ (regathering only, no branches).
printf '%s\n' "box40|--set box.length_x=40 --set box.length_y=40 --set species.heavy.count=250 --set species.light.count=427" \
  "bowl006|--set box.bowl_drop=0.06" "light200|--set species.light.count=200" | xargs -P "$jobs" -I@ bash -c '
  IFS="|" read -r name sets <<< "@"
  d=$out/$name
  if [ -f "$d/checkpoint.bin" ]; then "$sb" simulate --resume "$d" --periods 20000 > /dev/null
  else rm -rf "$d"; "$sb" simulate models/S2_A0.062.toml $sets --set simulation.seed=7 \
         --set simulation.snapshot_every=5 --set simulation.checkpoint_every=5000 --periods 20000 --out "$d" > /dev/null; fi
  "$sb" analyze "$d" --skip 2000 --no-plots > /dev/null'
bursts=4,5,6,7,8,9,10,11,12,13,14,15,16,17,18,19
branch() {  # PARENT NAME LAG INTERVENTIONS
  $py tools/plots/branch_bursts.py "$out/$1" "$out/$2" --bursts $bursts --lag "$3" --copies 6 --interventions "$4" \
    --jobs "$jobs" --sb "$sb" > /dev/null
}
branch A0.055 edits_055 150 none,spin0,heavy_spin0,light_spin0,heavy_lock,light_cold,positions_only,untrap,light_scatter
for lag in 50 300 400; do branch A0.055 lag${lag}_055 "$lag" none,light_scatter; done
branch A0.062 control_062 150 none,light_scatter
branch A0.066 control_066 150 none,light_scatter
branch bowl006 control_bowl006 150 none,light_scatter
branch box40 control_box40 150 none,light_scatter
names="edits_055 lag50_055 lag300_055 lag400_055 control_062 control_066 control_bowl006 control_box40"
mkdir -p docs/validation
{
  echo "# tools/branch_experiment.sh: six copies of the state 150 T (or the lag given) after each of the bursts 4-19 of"
  echo "# the bundled S2 at amplitude A (seed 7), each copy's velocities changed by 1e-9, some edited; onset of the next burst."
  for n in $names; do $py tools/plots/branch_bursts.py --summarise "$out/$n" | sed "s|^$out/||"; done
} > docs/validation/branch_bursts.txt
$py - "$out" $names > docs/validation/branch_bursts.csv <<'PY'
import csv, sys
out, names = sys.argv[1], sys.argv[2:]
w = csv.writer(sys.stdout)
for k, name in enumerate(names):
    rows = list(csv.reader(open("%s/%s/branches.csv" % (out, name))))
    if k == 0:
        w.writerow(["set", "amplitude"] + rows[0])
    for r in rows[1:]:
        w.writerow([name, "0." + name.split("_")[-1] if name.split("_")[-1].isdigit() else "0.062"] + r)
PY
# The branch points' light gas as each edit at A = 0.055 leaves it (copy 0; nothing run).
$py tools/plots/branch_bursts.py "$out/A0.055" "$out/edits_055" --bursts $bursts --lag 150 --describe \
  --interventions none,spin0,heavy_spin0,light_spin0,heavy_lock,light_cold,positions_only,untrap,light_scatter \
  > docs/validation/branch_states.csv
# How the parents' clusters regather after each burst, and whether the next burst waits for it.
for r in A0.055 A0.062 A0.066 box40 bowl006 light200; do $py tools/plots/regathering.py "$out/$r"; done | sed "s|^$out/||" \
  > docs/validation/regathering.txt
cat docs/validation/branch_bursts.txt docs/validation/regathering.txt
