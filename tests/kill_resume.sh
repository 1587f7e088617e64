#!/bin/sh
# kill_resume.sh RLARM WORKDIR - crash-safe training (issue 5), against an
# uninterrupted run of the same training:
#   1. SIGKILL: one run killed again and again, each time at a moment from a
#      fixed list (fractions of the reference run's time: reproducible, as far as a
#      scheduler allows), each time resumed with --resume; after every kill the
#      checkpoint loads and the log holds at most --checkpoint-every cycles more
#      than it; the finished run's tables.bin equals the reference byte for byte
#      and its log.csv equals it but for the wall_s column.
#   2. SIGINT: a run interrupted by Ctrl-C exits 130 with a checkpoint of every
#      cycle it logged; resumed, it equals the reference as above.
# Prints one summary line; exits 1 on the first failure.
set -u
RLARM=${1:?usage: kill_resume.sh RLARM WORKDIR}
WORK=${2:?usage: kill_resume.sh RLARM WORKDIR}
CYCLES=60
EVERY=2
ARGS="--trials 2000 --seed 7 --checkpoint-every $EVERY --cycles $CYCLES"
# When each kill comes, after the (re)start of a run (after its first checkpoint,
# for the first run), as a fraction of the uninterrupted run's wall time: the same
# moments in cycles on a fast machine and a slow one. They add up to 0.9, so that
# the last kill normally lands before the end.
FRACTIONS="0.06 0.12 0.02 0.2 0.08 0.15 0.03 0.1 0.01 0.13"

fail() {
    echo "kill_resume: FAIL: $*" >&2
    exit 1
}

# Cycles recorded in a checkpoint (u32 at byte 160 of the format in trainer/io/tables.h).
ckpt_cycles() {
    od -An -t u4 -j 160 -N 4 "$1" | tr -d ' '
}

log_rows() {
    echo $(($(wc -l <"$1") - 1))
}

# The log without its last column, wall_s.
strip_wall() {
    sed 's/,[^,]*$//' "$1"
}

same_as() { # REF DIR WHAT: DIR's tables and log (but wall_s) equal REF's
    cmp -s "$1/tables.bin" "$2/tables.bin" || fail "$3: tables.bin differs from the uninterrupted run"
    strip_wall "$1/log.csv" >"$WORK/ref.log"
    strip_wall "$2/log.csv" >"$WORK/got.log"
    cmp -s "$WORK/ref.log" "$WORK/got.log" || fail "$3: log.csv (but wall_s) differs from the uninterrupted run"
}

wait_for_file() { # FILE PID: until FILE exists or PID is gone
    while [ ! -e "$1" ] && kill -0 "$2" 2>/dev/null; do sleep 0.005; done
}

# kill_after ARGS DIR DELAY FIRST: start training DIR with ARGS (FIRST=1: a fresh run,
# waited for until its first checkpoint; else --resume), SIGKILL it DELAY seconds
# later; rc is its exit status (137 when the kill landed, 0 when it had finished).
kill_after() {
    if [ "$4" = 1 ]; then
        # shellcheck disable=SC2086
        "$RLARM" train $1 --out "$2" 2>/dev/null &
        pid=$!
        wait_for_file "$2/checkpoint.bin" $pid
    else
        # shellcheck disable=SC2086
        "$RLARM" train $1 --resume --out "$2" 2>/dev/null &
        pid=$!
    fi
    sleep "$3"
    kill -KILL $pid 2>/dev/null
    { wait $pid; } 2>/dev/null
    rc=$?
}

rm -rf "$WORK" && mkdir -p "$WORK" || fail "cannot create $WORK"
t0=$(date +%s%N)
# shellcheck disable=SC2086
"$RLARM" train $ARGS --out "$WORK/ref" 2>/dev/null || fail "the uninterrupted run failed"
ms=$((($(date +%s%N) - t0) / 1000000))
DELAYS=$(echo "$FRACTIONS" | awk -v ms="$ms" '{ for (i = 1; i <= NF; i++) printf "%.3f ", $i * ms / 1000 }')

# ---- 1. SIGKILL at seeded moments, resume after each ------------------------------
K="$WORK/kill"
kills=0
finished=0
at=""
first=1
for d in $DELAYS; do
    kill_after "$ARGS" "$K" "$d" $first
    first=0
    if [ $rc -eq 0 ]; then
        finished=1 # the run ended before this kill: the chain is over
        break
    fi
    [ $rc -eq 137 ] || fail "a killed run exited $rc (want 137, SIGKILL)"
    [ -e "$K/checkpoint.bin" ] || fail "no checkpoint after a kill"
    c=$(ckpt_cycles "$K/checkpoint.bin")
    rows=$(log_rows "$K/log.csv")
    [ "$rows" -ge "$c" ] || fail "the log has $rows rows, the checkpoint $c cycles"
    [ $((rows - c)) -le $EVERY ] || fail "a kill lost $((rows - c)) cycles (at most $EVERY allowed)"
    kills=$((kills + 1))
    at="$at $c"
done
if [ $finished = 0 ]; then
    # shellcheck disable=SC2086
    "$RLARM" train $ARGS --resume --out "$K" 2>/dev/null || fail "the last resume failed"
fi
[ $kills -ge 5 ] || fail "only $kills kills landed before the run ended (want 5 or more)"
same_as "$WORK/ref" "$K" "SIGKILL x $kills"

# ---- 1b. SIGKILL while checkpoints are being written ---------------------------------
# Short cycles and a checkpoint after every one: about half the time goes to
# writing checkpoint.bin (temporary file, fsync, rename), so most kills land there.
W="$WORK/write"
WARGS="--trials 100 --seed 3 --checkpoint-every 1 --cycles 150"
# shellcheck disable=SC2086
"$RLARM" train $WARGS --out "$WORK/wref" 2>/dev/null || fail "the uninterrupted short-cycle run failed"
t0=$(date +%s%N)
# shellcheck disable=SC2086
"$RLARM" train $WARGS --out "$W" --force 2>/dev/null || fail "the short-cycle run failed"
wms=$((($(date +%s%N) - t0) / 1000000))
rm -rf "$W"
wkills=0
wstale=0
first=1
for f in 0.1 0.15 0.05 0.2 0.12 0.08; do
    d=$(awk -v ms="$wms" -v f="$f" 'BEGIN { printf "%.3f", f * ms / 1000 }')
    kill_after "$WARGS" "$W" "$d" $first
    first=0
    [ $rc -eq 0 ] && break
    [ $rc -eq 137 ] || fail "a killed short-cycle run exited $rc"
    wkills=$((wkills + 1))
    wstale=$((wstale + $(find "$W" -name '*.tmp*' | wc -l)))
done
# shellcheck disable=SC2086
"$RLARM" train $WARGS --resume --out "$W" 2>/dev/null || [ -e "$W/tables.bin" ] || fail "the short-cycle resume failed"
[ "$(find "$W" -name '*.tmp*' | wc -l)" -eq 0 ] || fail "temporary files left after the resume"
same_as "$WORK/wref" "$W" "short cycles, $wkills kills"

# ---- 2. SIGINT: checkpoint and clean exit, then resume --------------------------------
I="$WORK/int"
# shellcheck disable=SC2086
"$RLARM" train $ARGS --out "$I" 2>"$WORK/int.err" &
pid=$!
wait_for_file "$I/checkpoint.bin" $pid
sleep "$(awk -v ms="$ms" 'BEGIN { printf "%.3f", 0.3 * ms / 1000 }')"
kill -INT $pid
{ wait $pid; } 2>/dev/null
rc=$?
[ $rc -eq 130 ] || fail "SIGINT: exit $rc (want 130); stderr: $(cat "$WORK/int.err")"
grep -q "interrupted after cycle" "$WORK/int.err" || fail "SIGINT: no message on stderr"
c=$(ckpt_cycles "$I/checkpoint.bin")
rows=$(log_rows "$I/log.csv")
[ "$rows" -eq "$c" ] || fail "SIGINT: the log has $rows rows, the checkpoint $c cycles (want equal)"
[ ! -e "$I/tables.bin" ] || fail "SIGINT: tables.bin written by an interrupted run"
# shellcheck disable=SC2086
"$RLARM" train $ARGS --resume --out "$I" 2>/dev/null || fail "SIGINT: the resume failed"
same_as "$WORK/ref" "$I" "SIGINT at cycle $c"

echo "kill_resume: OK: $kills SIGKILLs at fractions of ${ms} ms (checkpoints at cycles$at) and 1 SIGINT (cycle $c) of a $CYCLES-cycle run, $wkills SIGKILLs of a run writing a checkpoint every cycle ($wstale of them mid-write: a temporary file left, the old checkpoint intact, the file removed by the resume); each resumed: tables.bin bit-identical, log.csv identical but wall_s"
