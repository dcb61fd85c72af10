#!/usr/bin/env bash
# The cluster probe (docs/simulator.md, "Cluster probe"; `shallowbox probe`) over the scenes
# whose readiness docs/VALIDATION.md measures in the full simulator.  Every run is the bundled
# S2_A0.062 scene with --set changes, 200 trials of 300 T, seed 1.  Two stages:
#   scenes   the lid x amplitude grid (L_z 1.74, 1.76, 1.78 x A/sigma 0.055, 0.062, 0.07), the
#            heavy restitution (0.92, 0.96; and 0.96 at L_z 1.74, 0.98 at 1.70, where the full
#            simulator bursts again), the mass ratio (5, 10), the bowl (6 %) and the heavy
#            grains' beta0 (0.6), each with 5, 15 and 25 trapped light grains at spacing
#            1.05 sigma, and the bundled scene and L_z 1.74 at spacings 1.02 and 1.1
#            -> docs/validation/cluster_probe.csv (~15 min on 2 cores)
#   matched  each validation run's scene (docs/VALIDATION.md) with the light grains its
#            gathered cluster held 400-600 T after a burst in the full simulator (`analyze`:
#            cluster_after_burst of runs/validation/*, rounded; written out below so that the
#            stage reruns without the runs) -> docs/validation/cluster_probe_matched.csv (~5 min)
#   table    every validation run's scene (tools/validation.sh; light200 and h170_seed2 share
#            train_062's and h170's) at 5, 10, 15, 20, 25 and 30 trapped light grains: the
#            readiness table the lattice's trigger gate reads (docs/lattice.md, "Readiness gate")
#            -> docs/validation/cluster_probe_table.csv (~35 min on 2 cores)
#   expansion  every validation scene (as `table`) at 25 trapped grains, each trial that bursts
#            followed 300 T more: the burst's expansion ln(delta_max^2/delta_0^2) from the one
#            prepared state, beside the full run's (`analyze`: burst_expansion), the largest
#            cluster's area fraction at the follow's end, beside the full run's 200-400 T after a
#            burst (`analyze`: cluster_after_burst), and the expansion's spread over the trials,
#            beside the full run's expansion sd and burst-size CV (`analyze`: quiet_stretches)
#            -> docs/validation/cluster_probe_expansion.csv (~6 min on 2 cores)
#   pairs    where the heavy restitution acts: at the plates (the species' own restitution) or
#            in the heavy-heavy or light-heavy collisions ([[pairs.override]] holding those at
#            the bundled mixing values, or raised alone), 15 trapped grains
#            -> docs/validation/cluster_probe_pairs.csv (~2 min)
# Each writes its CSV (one row per case; units in the header) and prints it; where a case is a
# validation run present under runs/validation, its readiness in the full simulator (attempts
# 400-600 T after a burst, how many grew, the share) fills the last three columns.
#   tools/cluster_probe.sh [scenes|matched|pairs] [-jN]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
sb=${SB:-build/release/tools/shallowbox}
stage=scenes
jobs=2
for arg in "$@"; do
  case "$arg" in
    scenes|matched|table|expansion|pairs) stage=$arg ;;
    -j*) jobs=${arg#-j} ;;
    *) echo "usage: tools/cluster_probe.sh [scenes|matched|table|expansion|pairs] [-jN]" >&2; exit 2 ;;
  esac
done
out=docs/validation/cluster_probe.csv
[ "$stage" = matched ] && out=docs/validation/cluster_probe_matched.csv
[ "$stage" = pairs ] && out=docs/validation/cluster_probe_pairs.csv
[ "$stage" = table ] && out=docs/validation/cluster_probe_table.csv
[ "$stage" = expansion ] && out=docs/validation/cluster_probe_expansion.csv
follow=0  # periods a trial that burst runs on (the expansion stage's measurement)
[ "$stage" = expansion ] && follow=300
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
scene=models/S2_A0.062.toml
cases=()  # label|spacing|trapped|--set ...
if [ "$stage" = scenes ]; then
  for t in 5 15 25; do
    for h in 1.74 1.76 1.78; do
      for a in 0.055 0.062 0.07; do cases+=("lid_amplitude|1.05|$t|box.height=$h drive.amplitude=$a"); done
    done
    cases+=("heavy_restitution|1.05|$t|species.heavy.restitution=0.92")
    cases+=("heavy_restitution|1.05|$t|species.heavy.restitution=0.96")
    cases+=("lid_restitution|1.05|$t|box.height=1.74 species.heavy.restitution=0.96")
    cases+=("lid_restitution|1.05|$t|box.height=1.70 species.heavy.restitution=0.98")
    cases+=("mass|1.05|$t|species.heavy.mass=5")
    cases+=("mass|1.05|$t|species.heavy.mass=10")
    cases+=("bowl|1.05|$t|box.bowl_drop=0.06")
    cases+=("beta_heavy|1.05|$t|species.heavy.tangential_restitution=0.6")
  done
  for s in 1.02 1.1; do
    cases+=("spacing|$s|15|box.height=1.78")
    cases+=("spacing|$s|15|box.height=1.74")
  done
elif [ "$stage" = table ] || [ "$stage" = expansion ]; then
  counts="5 10 15 20 25 30"
  [ "$stage" = expansion ] && counts=25
  for t in $counts; do
    cases+=("train_062|1.05|$t|box.height=1.78")
    cases+=("train_mass5|1.05|$t|species.heavy.mass=5")
    cases+=("held_055|1.05|$t|scene=models/S2_A0.055.toml")
    cases+=("held_058|1.05|$t|drive.amplitude=0.058")
    cases+=("held_066|1.05|$t|drive.amplitude=0.066")
    cases+=("held_062_flat|1.05|$t|box.bottom=flat")
    cases+=("held_062_betaH06|1.05|$t|species.heavy.tangential_restitution=0.6")
    cases+=("held_062_bowl006|1.05|$t|box.bowl_drop=0.06")
    cases+=("held_062_h170|1.05|$t|box.height=1.70")
    cases+=("held_062_box40|1.05|$t|box.length_x=40 box.length_y=40 species.heavy.count=250 species.light.count=427")
    cases+=("held_062_betaL01|1.05|$t|species.light.tangential_restitution=-0.1")
    cases+=("held_062_h176_10seeds|1.05|$t|box.height=1.76")
    cases+=("held_062_h174_10seeds|1.05|$t|box.height=1.74")
    cases+=("held_062_h172|1.05|$t|box.height=1.72")
    cases+=("held_062_mass4|1.05|$t|species.heavy.mass=4")
    cases+=("held_062_mass6|1.05|$t|species.heavy.mass=6")
    cases+=("held_062_mass10|1.05|$t|species.heavy.mass=10")
    cases+=("held_062_eH092|1.05|$t|species.heavy.restitution=0.92")
    cases+=("held_062_eH096|1.05|$t|species.heavy.restitution=0.96")
  done
elif [ "$stage" = pairs ]; then
  # The bundled scene with its heavy-heavy (alpha 0.94) and light-heavy (0.955, the arithmetic
  # mixing) collisions pinned by overrides, or one of them raised; a scene=FILE entry names it.
  pinned() {  # FILE alpha_HH alpha_LH
    { cat "$scene"
      printf '\n[[pairs.override]]\nspecies = ["heavy", "heavy"]\nrestitution = %s\n' "$2"
      printf 'tangential_restitution = 0.45\nstatic_friction = 0.1\ndynamic_friction = 0.05\n'
      printf '\n[[pairs.override]]\nspecies = ["light", "heavy"]\nrestitution = %s\n' "$3"
      printf 'tangential_restitution = 0.075\nstatic_friction = 0.1\ndynamic_friction = 0.05\n'
    } > "$1"
  }
  pinned "$tmp/pairs_bundled.toml" 0.94 0.955
  pinned "$tmp/pairs_hh096.toml" 0.96 0.955
  pinned "$tmp/pairs_lh0965.toml" 0.94 0.965
  cases+=("pairs_pinned|1.05|15|scene=$tmp/pairs_bundled.toml")
  cases+=("plates_092|1.05|15|scene=$tmp/pairs_bundled.toml species.heavy.restitution=0.92")
  cases+=("plates_096|1.05|15|scene=$tmp/pairs_bundled.toml species.heavy.restitution=0.96")
  cases+=("heavy_heavy_096|1.05|15|scene=$tmp/pairs_hh096.toml")
  cases+=("light_heavy_0965|1.05|15|scene=$tmp/pairs_lh0965.toml")
else
  # run|trapped light grains 400-600 T after a burst (full simulator)|the run's changes.
  # Left out: light200 (the probe has no gas: it is train_062's scene with 18), m_H = 4 and 5
  # (they burst before the cluster gathers: no count).
  cases+=("train_062|1.05|18|box.height=1.78")
  cases+=("held_055|1.05|16|drive.amplitude=0.055")
  cases+=("held_058|1.05|18|drive.amplitude=0.058")
  cases+=("held_066|1.05|19|drive.amplitude=0.066")
  cases+=("held_062_mass6|1.05|20|species.heavy.mass=6")
  cases+=("held_062_mass10|1.05|9|species.heavy.mass=10")
  cases+=("held_062_eH092|1.05|12|species.heavy.restitution=0.92")
  cases+=("held_062_eH096|1.05|20|species.heavy.restitution=0.96")
  cases+=("held_062_h176_10seeds|1.05|16|box.height=1.76")
  cases+=("held_062_h174_10seeds|1.05|14|box.height=1.74")
  cases+=("held_062_h172|1.05|13|box.height=1.72")
  cases+=("held_062_h170|1.05|15|box.height=1.70")
  cases+=("held_062_h170_seed2|1.05|17|box.height=1.70")
  cases+=("held_062_betaH06|1.05|13|species.heavy.tangential_restitution=0.6")
  cases+=("held_062_bowl006|1.05|14|box.bowl_drop=0.06")
  cases+=("held_062_betaL01|1.05|21|species.light.tangential_restitution=-0.1")
  cases+=("held_062_box40|1.05|25|box.length_x=40 box.length_y=40 species.heavy.count=250 species.light.count=427")
fi
i=0
for c in "${cases[@]}"; do
  printf '%s\n' "$i|$c"
  i=$((i + 1))
done > "$tmp/cases"
# Each case on one core (the probe runs its trials on every core otherwise): -jN cases at a time.
export OMP_NUM_THREADS=1
export sb scene tmp follow
xargs -P "$jobs" -I{} bash -c '
  IFS="|" read -r i label spacing trapped sets <<< "{}"
  args=()
  for s in $sets; do
    case "$s" in scene=*) scene=${s#scene=} ;; *) args+=(--set "$s") ;; esac
  done
  [ "$follow" -gt 0 ] && args+=(--follow "$follow")
  "$sb" probe "$scene" "${args[@]}" --spacing "$spacing" --trapped "$trapped" --trials 200 --periods 300 --seed 1 --json \
    > "$tmp/$i.json"
  /usr/bin/python3 - "$tmp/$i.json" "$label" "$sets" > "$tmp/$i.csv" <<PY
import json, sys
r = json.load(open(sys.argv[1]))
sets = dict(kv.split("=", 1) for kv in sys.argv[3].split())
get = lambda k, d: sets.get(k, d)
m = r["median_onset"]
# The readiness of the full run beside the probe (matched stage): the attempts 400-600 T after
# a burst and the share that grew (analysis.json of runs/validation/RUN; pooled for an ensemble).
sim = ["", "", ""]
a_exp = None
try:
    a = json.load(open("runs/validation/%s/analysis.json" % sys.argv[2]))
    a_exp = a.get("burst_expansion")
    if a_exp is None:  # an ensemble: the mean over its seeds, each analysed on its own
        import glob
        seeds = [json.load(open(f)).get("burst_expansion") for f in
                 sorted(glob.glob("runs/validation/%s/seed_*/analysis.json" % sys.argv[2]))]
        seeds = [x for x in seeds if x is not None]
        a_exp = sum(seeds) / len(seeds) if seeds else None
    for b in a["attempts_after_burst"]:
        if b["time_since_burst"] == [400.0, 600.0] and b["attempts"] > 0:
            sim = [b["attempts"], b["grown"], "%.4f" % (b["grown"] / b["attempts"])]
    # The full run: its cluster area fraction 200-300 and 300-400 T after a burst.
    closing = {tuple(b["time_since_burst"]): b["area_fraction"] for b in a.get("cluster_after_burst", [])}
    sim_phi = [closing.get((200.0, 300.0)), closing.get((300.0, 400.0))]
    # The spread of its bursts: the sd of the expansion and the CV of the sizes (quiet_stretches; pooled for an ensemble).
    q = a.get("quiet_stretches") or dict()
    sim_spread = [q.get("expansion_sd"), q.get("burst_size_cv")]
except (OSError, KeyError, ValueError):
    sim_phi = [None, None]
    sim_spread = [None, None]
print(",".join(str(x) for x in [sys.argv[2], get("box.height", "1.78"), get("drive.amplitude", "0.062"),
      get("species.heavy.restitution", "0.94"), get("species.heavy.mass", "7.8"), get("box.bowl_drop", "0.04"),
      get("species.heavy.tangential_restitution", "0.45"), r["spacing"], r["trapped_light"], r["trials"], r["bursts"],
      "%.4f" % r["burst_share"], "%.4f" % r["burst_share_error"], "" if m is None else m,
      "%.4g" % r["hazard"], "%.4g" % r["hazard_error"], "%.4g" % r["fixed_point_energy"], "%.3g" % r["wall_seconds"], *sim]
      # The expansion stage: the burst expansion of the probe and of the full run (blank for a pooled ensemble).
      + ([] if r["follow"] == 0 else [r["follow"]] + ["" if x is None else "%.4f" % x for x in
                                                     (r["mean_expansion"], r["mean_expansion_error"], a_exp,
                                                      r["mean_area_fraction_after"], r["mean_area_fraction_after_error"],
                                                      *sim_phi, r["expansion_sd"], *sim_spread)])))
PY
' < "$tmp/cases"
{
  echo "case,box.height[sigma],drive.amplitude[sigma],species.heavy.restitution,species.heavy.mass[m_L],box.bowl_drop,species.heavy.tangential_restitution,spacing[sigma],trapped_light,trials,bursts,burst_share,burst_share_error,median_onset[T],hazard[per 1e3 T],hazard_error[per 1e3 T],fixed_point_energy[m_L*(sigma*omega)^2],wall_seconds[s],sim_attempts_400_600,sim_grown_400_600,sim_readiness$(
    [ "$follow" -gt 0 ] && printf ',follow[T],expansion,expansion_error,sim_burst_expansion,area_fraction_after,area_fraction_after_error,sim_area_fraction_200_300,sim_area_fraction_300_400,expansion_sd,sim_expansion_sd,sim_burst_size_cv')"
  for ((k = 0; k < i; k++)); do cat "$tmp/$k.csv"; done
} > "$tmp/all.csv"
mv "$tmp/all.csv" "$out"
column -s, -t < "$out"
