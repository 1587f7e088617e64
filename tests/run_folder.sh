#!/bin/sh
# run_folder.sh RLARM RLARM_FI WORK - a run folder holds one run (issue 10). Sequences
# a user might try, each checked for its exit status, its message and what it leaves:
#   - a second train, train --force, train --resume or eval --out on a folder in use:
#     refused at once (exit 2, "in use"), the first run unharmed
#   - a resume with an option that disagrees with the checkpoint (--trials, --size,
#     --seed, --preset, --sigma-min, --sigma-max, --literal, --model, --scenario):
#     exit 2 naming the option, no byte of the folder changed
#   - a resume over a log with a torn, fused, duplicated, out-of-order or NUL row, or
#     another run's log: exit 2 naming the line (or the rows), nothing changed
#   - --force over a finished run that fails before its first checkpoint: a resume
#     refuses (the old checkpoint is gone), it never continues the old run
# Prints one summary line with the number of sequences; exits 1 on the first failure.
set -u
RLARM=${1:?usage: run_folder.sh RLARM RLARM_FI WORK}
FI=${2:?usage: run_folder.sh RLARM RLARM_FI WORK}
WORK=${3:?usage: run_folder.sh RLARM RLARM_FI WORK}
ARGS="--trials 100 --seed 4 --size 1024 --checkpoint-every 2"
n=0

fail() {
    echo "run_folder: FAIL: $*" >&2
    exit 1
}
digest() { (cd "$1" && find . -type f ! -name rlarm.lock | sort | xargs cat | cksum); }

# expect WHAT WANT_RC PATTERN CMD...: run CMD, want exit WANT_RC and PATTERN on stderr
expect() {
    what=$1 want=$2 pat=$3
    shift 3
    "$@" >/dev/null 2>"$WORK/err"
    rc=$?
    [ $rc -eq "$want" ] || fail "$what: exit $rc, want $want: $(cat "$WORK/err")"
    [ -z "$pat" ] || grep -q -- "$pat" "$WORK/err" || fail "$what: stderr does not say '$pat': $(cat "$WORK/err")"
    n=$((n + 1))
}

rm -rf "$WORK" && mkdir -p "$WORK" || fail "cannot create $WORK"
R="$WORK/run"
# shellcheck disable=SC2086
"$RLARM" train $ARGS --cycles 4 --out "$R" >/dev/null 2>&1 || fail "the first run failed"

# ---- two processes on one folder ---------------------------------------------------------
B="$WORK/busy"
# shellcheck disable=SC2086
"$RLARM" train $ARGS --cycles 400 --out "$B" >/dev/null 2>&1 &
pid=$!
while [ ! -e "$B/checkpoint.bin" ] && kill -0 $pid 2>/dev/null; do sleep 0.01; done
# shellcheck disable=SC2086
expect "second train" 2 "exists" "$RLARM" train $ARGS --cycles 4 --out "$B"
# shellcheck disable=SC2086
expect "second train --force" 2 "in use" "$RLARM" train $ARGS --cycles 4 --out "$B" --force
# shellcheck disable=SC2086
expect "train --resume beside it" 2 "in use" "$RLARM" train $ARGS --cycles 400 --out "$B" --resume
expect "eval --out beside it" 2 "in use" "$RLARM" eval --tables "$R/tables.bin" --out "$B"
kill -INT $pid
wait $pid
[ $? -eq 130 ] || fail "the busy run did not stop cleanly"
tr -d '\000' <"$B/log.csv" | cmp -s - "$B/log.csv" || fail "NUL bytes in the busy run's log"
# shellcheck disable=SC2086
"$RLARM" train $ARGS --cycles "$(($(wc -l <"$B/log.csv") + 1))" --out "$B" --resume >/dev/null 2>&1 ||
    fail "the busy run does not resume after the refused ones"
n=$((n + 1))

# ---- resume with options that disagree with the checkpoint -----------------------------
# a run killed after its cycle-2 checkpoint
K="$WORK/killed"
# shellcheck disable=SC2086
"$RLARM" train $ARGS --cycles 2 --out "$K" >/dev/null 2>&1 || fail "the short run failed"
rm -f "$K/tables.bin"
before=$(digest "$K")
printf 'tol = 0.09\n' >"$WORK/other.scn"
for opt in "--trials 99" "--size 2048" "--seed 5" "--preset case1" "--sigma-min 0.4" \
    "--sigma-max 9" "--literal" "--model rigid" "--scenario $WORK/other.scn"; do
    name=${opt%% *}
    [ "$name" = --scenario ] && name="another scenario"
    # shellcheck disable=SC2086
    expect "resume $opt" 2 "$name" "$RLARM" train $ARGS --cycles 4 --out "$K" --resume $opt
    [ "$(digest "$K")" = "$before" ] || fail "resume $opt changed the folder"
done
# the same options as the checkpoint's are accepted
cp -r "$K" "$WORK/same"
# shellcheck disable=SC2086
expect "resume with the checkpoint's own options" 0 "" "$RLARM" train $ARGS --cycles 4 --preset case2 \
    --out "$WORK/same" --resume
cmp -s "$WORK/same/tables.bin" "$R/tables.bin" || fail "the resumed run differs from the uninterrupted one"

# ---- resume over a damaged log ------------------------------------------------------------
# the log of the killed run: header and rows 1 and 2 (the checkpoint's)
L="$K/log.csv"
cp "$L" "$WORK/log.good"
damage() { # WHAT PATTERN SED-SCRIPT | -: damage the log, resume, want exit 2 and PATTERN
    cp "$WORK/log.good" "$L"
    if [ "$3" = - ]; then cat >"$L"; else sed -i "$3" "$L"; fi
    b=$(digest "$K")
    # shellcheck disable=SC2086
    expect "log: $1" 2 "$2" "$RLARM" train $ARGS --cycles 4 --out "$K" --resume
    [ "$(digest "$K")" = "$b" ] || fail "log: $1: the refused resume changed the folder"
}
{ sed -n 1,2p "$WORK/log.good"; sed -n 3p "$WORK/log.good" | tr -d '\n'; } | damage "torn last kept row" "log.csv:3: torn" -
damage "fused rows" "log.csv:2: 21 fields" '2{N;s/\n//}'
damage "duplicated row" "log.csv:3: the row of cycle 1" '2p'
damage "rows out of order" "log.csv:2: the row of cycle 2" '2{h;d}; 3G'
damage "NUL in a row" "log.csv:2: a NUL byte" '2s/,/,\x00/'
damage "not a number" "log.csv:3: field 2" '3s/^2,[0-9]*/2,x/'
damage "bad header" "log.csv:1: not the log" '1s/cycle/cycles/'
damage "short log" "has 1 rows" '3,$d'
# another run's log: a run of another seed (rows as good as the checkpoint's own)
# shellcheck disable=SC2086
"$RLARM" train $ARGS --cycles 2 --seed 8 --out "$WORK/again" >/dev/null 2>&1 || fail "the second short run failed"
cp "$WORK/again/log.csv" "$WORK/log.other"
damage "another run's log inserted" "log.csv:2:" "1r $WORK/log.other"
cp "$WORK/log.other" "$L"
b=$(digest "$K")
# shellcheck disable=SC2086
expect "log: another run's log, whole" 2 "not the rows the checkpoint" "$RLARM" train $ARGS --cycles 4 --out "$K" --resume
[ "$(digest "$K")" = "$b" ] || fail "another run's log: the folder changed"
cp "$WORK/log.good" "$L"

# ---- --force that fails before its first checkpoint, then --resume -------------------------
F="$WORK/forced"
cp -r "$R" "$F"
# the 2nd rename is the first checkpoint's (the 1st installs the new log)
# shellcheck disable=SC2086
RLARM_FI=rename:2 expect "--force failing at its first checkpoint" 1 "checkpoint.bin" \
    "$FI" train $ARGS --cycles 4 --seed 9 --out "$F" --force
[ ! -e "$F/checkpoint.bin" ] && [ ! -e "$F/tables.bin" ] || fail "--force left the old run's checkpoint or tables"
# shellcheck disable=SC2086
expect "resume after the failed --force" 2 "checkpoint.bin" "$RLARM" train $ARGS --cycles 4 --out "$F" --resume
expect "eval of the replaced run's tables" 2 "tables.bin" "$RLARM" eval --tables "$F/tables.bin"

echo "run_folder: OK: $n run-folder sequences (a busy folder x 4 commands; 9 disagreeing resume options; damaged or foreign logs; --force failing before its first checkpoint): each refused or completed as specified, nothing changed by a refusal"
