#!/usr/bin/env bash
# Throughput of `shallowbox sweep` (docs/PERFORMANCE.md): the same four S2 runs (two amplitudes x
# two seeds, PERIODS each) with one thread and with two, simulated periods per second of wall
# time, and a check that both give the same sweep.csv (a run does not depend on the threads).
#   bench/sweep_throughput.sh [PERIODS]      (default 4000; ~1.5 min on 2 cores)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
sb=${SB:-build/release/tools/shallowbox}
periods=${1:-4000}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
declare -A rate
for threads in 1 2; do
  start=$(date +%s.%N)
  "$sb" sweep models/S2_A0.062.toml --param drive.amplitude=0.058,0.062 --seeds 1:2 --periods "$periods" --skip 0 \
    --surrogates 0 --no-plot --threads "$threads" --out "$work/t$threads" > /dev/null
  end=$(date +%s.%N)
  rate[$threads]=$(awk -v p="$periods" -v a="$start" -v b="$end" 'BEGIN { print 4 * p / (b - a) }')
  awk -v t="$threads" -v a="$start" -v b="$end" -v r="${rate[$threads]}" 'BEGIN { printf "threads %d: %.1f s, %.0f periods/s\n", t, b - a, r }'
done
awk -v a="${rate[1]}" -v b="${rate[2]}" 'BEGIN { printf "speed-up on 2 threads: %.2f\n", b / a }'
# wall_seconds (and its spread) differs; every other column must agree
drop_wall='NR == 1 { for (i = 1; i <= NF; ++i) keep[i] = $i !~ /^wall_seconds/ }
           { line = ""; for (i = 1; i <= NF; ++i) if (keep[i]) line = line $i ","; print line }'
awk -F, "$drop_wall" "$work/t1/sweep.csv" > "$work/a" && awk -F, "$drop_wall" "$work/t2/sweep.csv" > "$work/b"
cmp -s "$work/a" "$work/b" && echo "sweep.csv identical with 1 and 2 threads (but the timing columns)" || { echo "sweep.csv differs"; exit 1; }
