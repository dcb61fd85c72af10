#!/usr/bin/env bash
# A run whose writes start failing (file-size limit: the kernel refuses writes past 60 KiB, as a
# full disk would) stops with exit 1 and a message naming the file, leaves no temporary and no
# crash, and its last checkpoint resumes to exactly the run that never failed.
#   write_failure_test.sh SHALLOWBOX SCENE WORKDIR
set -u
sb=$1 scene=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
small="--set species.light.count=100 --set species.heavy.count=60 --set simulation.checkpoint_every=50"
( trap '' XFSZ; ulimit -f 60; "$sb" simulate "$scene" $small --periods 1500 --out "$work/failed" ) 2> "$work/err"
rc=$?
[ $rc = 1 ] || { echo "exit $rc, expected 1"; cat "$work/err"; exit 1; }
grep -q "write failed (disk full?)" "$work/err" || { echo "no write-failure message:"; cat "$work/err"; exit 1; }
if ls "$work/failed" | grep -q '\.tmp'; then echo "temporaries left: $(ls "$work/failed")"; exit 1; fi
"$sb" simulate --resume "$work/failed" --periods 1500 > /dev/null || { echo "resume failed"; exit 1; }
"$sb" simulate "$scene" $small --periods 1500 --out "$work/straight" > /dev/null || exit 1
cmp "$work/failed/checkpoint.bin" "$work/straight/checkpoint.bin" || { echo "resumed run differs"; exit 1; }
echo "write failure: exit 1, clean, resumed bitwise"
