#!/usr/bin/env bash
# Ctrl-C (SIGINT) during a run stops it at the end of a period with exit 130, a checkpoint
# there and a summary saying so; --resume then gives exactly the run that was never stopped.
#   interrupt_test.sh SHALLOWBOX SCENE WORKDIR
set -u
sb=$1 scene=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
small="--set species.light.count=100 --set species.heavy.count=60 --set simulation.checkpoint_every=1000"
"$sb" simulate "$scene" $small --periods 1000000 --out "$work/stopped" 2> "$work/err" &
pid=$!
# Interrupt once the run has begun (its first snapshot is written at the start).
for _ in $(seq 100); do [ -e "$work/stopped/snapshots/snapshot_00000000.h5" ] && break; sleep 0.1; done
sleep 0.5
kill -INT $pid
wait $pid
rc=$?
[ $rc = 130 ] || { echo "exit $rc, expected 130"; cat "$work/err"; exit 1; }
grep -q "interrupted after period" "$work/err" || { echo "no interruption message:"; cat "$work/err"; exit 1; }
p=$(/usr/bin/python3 -c "import json,sys; s=json.load(open(sys.argv[1])); assert s['interrupted_at_period']==s['periods']; print(s['periods'])" "$work/stopped/summary.json") || exit 1
[ "$p" -gt 0 ] || { echo "stopped at period $p"; exit 1; }
n=$((p + 100))
"$sb" simulate --resume "$work/stopped" --periods $n > /dev/null || { echo "resume failed"; exit 1; }
"$sb" simulate "$scene" $small --periods $n --out "$work/straight" > /dev/null || exit 1
cmp "$work/stopped/checkpoint.bin" "$work/straight/checkpoint.bin" || { echo "resumed run differs"; exit 1; }
echo "Ctrl-C at period $p: exit 130, checkpoint there, resumed bitwise to $n"
