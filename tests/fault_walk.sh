#!/bin/sh
# fault_walk.sh RLARM_FI WORK [CYCLES] - fault injection over every I/O call (issue 10).
#
# RLARM_FI is the trainer built with -DRLARM_FAULT_INJECT=1 (trainer/io/fio.h): the
# environment variable RLARM_FI=N makes its Nth open, mkdir, unlink, write, fsync,
# rename or close fail
# (N+: that one and every later one). Three jobs are walked, each over every N from 1
# to the number of I/O calls it makes, once and for ever:
#   train   a fresh `train --force` over a folder holding a finished run
#   resume  `train --resume` of a run killed between checkpoints
#   eval    `eval --out --summary` over a folder holding that evaluation already
# After each injected fault: the exit status is not 0, stderr names a file and the
# errno text; no temporary file is left; every tables file or checkpoint in the
# folder loads; eval's files are the complete old ones; and a rerun (--resume when a
# checkpoint is there, else the same command) succeeds with tables.bin and the eval
# files equal to an uninterrupted run's byte for byte.
# Prints one summary line with the number of injection points survived.
set -u
FI=${1:?usage: fault_walk.sh RLARM_FI WORK [CYCLES]}
WORK=${2:?usage: fault_walk.sh RLARM_FI WORK [CYCLES]}
CYCLES=${3:-3}
ARGS="--trials 40 --seed 5 --size 256 --checkpoint-every 1 --cycles $CYCLES"

fail() {
    echo "fault_walk: FAIL: $*" >&2
    exit 1
}

rm -rf "$WORK" && mkdir -p "$WORK" || fail "cannot create $WORK"
# shellcheck disable=SC2086
"$FI" train $ARGS --out "$WORK/ref" >/dev/null 2>&1 || fail "the reference run failed"
"$FI" eval --tables "$WORK/ref/tables.bin" --out "$WORK/ref" --summary >/dev/null 2>&1 ||
    fail "the reference eval failed"
EVAL_FILES="eval.csv summary.txt trace_motion1.csv trace_motion2.csv"

# The state of a run killed between checkpoints: the checkpoint of the next-to-last
# cycle and one more row in the log.
# shellcheck disable=SC2086
"$FI" train $(echo "$ARGS" | sed "s/--cycles $CYCLES/--cycles $((CYCLES - 1))/") \
    --out "$WORK/killed" >/dev/null 2>&1 || fail "the short run failed"
sed -n "$((CYCLES + 1))p" "$WORK/ref/log.csv" >>"$WORK/killed/log.csv"
rm -f "$WORK/killed/tables.bin"

job() { # JOB DIR: run job JOB in folder DIR
    case $1 in
    # shellcheck disable=SC2086
    train) "$FI" train $ARGS --out "$2" --force ;;
    # shellcheck disable=SC2086
    resume) "$FI" train $ARGS --out "$2" --resume ;;
    eval) "$FI" eval --tables "$2/tables.bin" --out "$2" --summary ;;
    esac
}

prepare() { # JOB DIR: the folder as the job finds it
    rm -rf "$2"
    case $1 in
    train | eval) cp -r "$WORK/ref" "$2" ;;
    resume) cp -r "$WORK/killed" "$2" ;;
    esac
}

# Is every file in DIR sane after a fault?
check_after() { # JOB DIR WHAT
    [ -z "$(find "$2" -name '*.tmp*')" ] || fail "$3: temporary file left: $(find "$2" -name '*.tmp*')"
    for f in tables.bin checkpoint.bin; do
        [ -e "$2/$f" ] || continue
        "$FI" eval --tables "$2/$f" >/dev/null 2>"$WORK/load.err" ||
            fail "$3: $f does not load: $(cat "$WORK/load.err")"
    done
    if [ "$1" = eval ]; then
        for f in $EVAL_FILES; do
            cmp -s "$WORK/ref/$f" "$2/$f" || fail "$3: $f is not the complete old file"
        done
    fi
}

rerun() { # JOB DIR WHAT
    if [ "$1" != eval ] && [ -e "$2/checkpoint.bin" ]; then
        # shellcheck disable=SC2086
        "$FI" train $ARGS --out "$2" --resume >/dev/null 2>"$WORK/rerun.err"
    else
        job "$1" "$2" >/dev/null 2>"$WORK/rerun.err"
    fi || fail "$3: the rerun failed: $(cat "$WORK/rerun.err")"
    cmp -s "$WORK/ref/tables.bin" "$2/tables.bin" || fail "$3: the rerun's tables.bin differs"
    if [ "$1" = eval ]; then
        for f in $EVAL_FILES; do
            cmp -s "$WORK/ref/$f" "$2/$f" || fail "$3: the rerun's $f differs"
        done
    fi
}

total=0
counts=""
for j in train resume eval; do
    D="$WORK/$j"
    prepare $j "$D"
    RLARM_FI_REPORT="$WORK/report" job $j "$D" >/dev/null 2>&1 || fail "$j without a fault failed"
    calls=$(sed 's/calls \([0-9]*\) .*/\1/' "$WORK/report")
    [ "$calls" -gt 0 ] || fail "$j: no I/O call counted"
    counts="$counts $j $calls,"
    n=1
    while [ $n -le "$calls" ]; do
        for mode in "" "+"; do
            what="$j, I/O call $n$mode of $calls"
            prepare $j "$D"
            RLARM_FI="$n$mode" RLARM_FI_REPORT="$WORK/report" job $j "$D" >/dev/null 2>"$WORK/err"
            rc=$?
            [ $rc -ne 0 ] || fail "$what: exit 0 after a failed call"
            grep -q 'fired [1-9]' "$WORK/report" || fail "$what: the fault did not fire"
            grep -qE ': (No space left on device|Input/output error)' "$WORK/err" ||
                fail "$what: stderr does not say which file and why: $(cat "$WORK/err")"
            check_after $j "$D" "$what"
            rerun $j "$D" "$what"
            total=$((total + 1))
        done
        n=$((n + 1))
    done
done
echo "fault_walk: OK: $total injection points survived ($CYCLES-cycle runs; I/O calls:${counts%,}; each failed once and for ever): non-zero exit naming the file and errno, old files intact, rerun bit-identical"
