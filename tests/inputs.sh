#!/bin/sh
# inputs.sh RLARM WORK - inputs that used to be taken (issue 10): lines of any
# length, NUL and raw bytes, a byte-order mark and CR endings, special files,
# simulate's non-finite states and unbounded work, eval's default traces in a
# scenario that does not allow one of them. Prints one summary line; exits 1 on the
# first failure.
set -u
RLARM=${1:?usage: inputs.sh RLARM WORK}
WORK=${2:?usage: inputs.sh RLARM WORK}
n=0
fail() {
    echo "inputs: FAIL: $*" >&2
    exit 1
}
# expect WHAT WANT_RC PATTERN CMD...: exit WANT_RC within 20 s, PATTERN on stderr (if
# not empty), and no byte outside printable ASCII in the message
expect() {
    what=$1 want=$2 pat=$3
    shift 3
    timeout 20 "$@" >"$WORK/out" 2>"$WORK/err"
    rc=$?
    [ $rc -eq "$want" ] || fail "$what: exit $rc, want $want: $(cat "$WORK/err")"
    [ -z "$pat" ] || grep -q -- "$pat" "$WORK/err" || fail "$what: stderr does not say '$pat': $(cat "$WORK/err")"
    LC_ALL=C grep -q '[^[:print:][:space:]]' "$WORK/err" && fail "$what: raw bytes in the message"
    n=$((n + 1))
}
rm -rf "$WORK" && mkdir -p "$WORK" || fail "cannot create $WORK"
SIM="simulate --state 1,0,0,0 --steps 2"
printf '1,2\n3,4\n' >"$WORK/t.txt"
"$RLARM" $SIM --torques "$WORK/t.txt" >"$WORK/ref.csv" || fail "simulate failed"

# ---- simulate --torques ---------------------------------------------------------------
# a 10,000-character line is one record, not two
{ printf '1.%09990d,2\n' 0; printf '3,4\n'; } >"$WORK/long.txt"
expect "a 10000-character torque line" 0 "" "$RLARM" $SIM --torques "$WORK/long.txt"
cmp -s "$WORK/out" "$WORK/ref.csv" || fail "the long line did not give the same trajectory"
printf '\357\273\2771,2\r\n3,4\r\n' >"$WORK/bom.txt"
expect "byte-order mark and CR LF" 0 "" "$RLARM" $SIM --torques "$WORK/bom.txt"
cmp -s "$WORK/out" "$WORK/ref.csv" || fail "BOM + CR LF did not give the same trajectory"
printf '1,2\r3,4\r' >"$WORK/cr.txt"
expect "CR-only line endings" 2 "cr.txt:1: holds a CR at column 4" "$RLARM" $SIM --torques "$WORK/cr.txt"
printf '1,2\n3,\0004\n' >"$WORK/nul.txt"
expect "a NUL inside a line" 2 "nul.txt:2: holds a NUL byte at column 3" "$RLARM" $SIM --torques "$WORK/nul.txt"
printf '1,2\n3,4\303\251\n' >"$WORK/utf8.txt"
expect "a byte beyond ASCII" 2 "utf8.txt:2: holds byte 0xC3 at column 4" "$RLARM" $SIM --torques "$WORK/utf8.txt"

# ---- special files, refused before they are read --------------------------------------------
mkfifo "$WORK/fifo" || fail "mkfifo failed"
for f in "$WORK/fifo:a FIFO" "/dev/zero:a character device" "$WORK:a folder"; do
    p=${f%%:*} kind=${f#*:}
    expect "--torques $kind" 2 "not a regular file ($kind)" "$RLARM" $SIM --torques "$p"
    expect "eval --tables $kind" 2 "not a regular file ($kind)" "$RLARM" eval --tables "$p"
    expect "train --scenario $kind" 2 "not a regular file ($kind)" "$RLARM" train --scenario "$p" --out "$WORK/never"
done
[ ! -e "$WORK/never" ] || fail "a refused scenario created the run folder"

# ---- scenario files: BOM and CR LF taken, raw bytes named ----------------------------------
printf '\357\273\277tol = 0.03\r\nmax_steps = 500\r\n' >"$WORK/bom.scn"
printf 'tol = 0.03\nmax_steps = 500\n' >"$WORK/plain.scn"
expect "scenario with BOM and CR LF" 0 "" "$RLARM" train --scenario "$WORK/bom.scn" --cycles 1 --trials 20 --out "$WORK/bom"
expect "the same scenario without them opens its tables" 0 "" "$RLARM" eval --tables "$WORK/bom/tables.bin" --scenario "$WORK/plain.scn"
printf 'tol = 0.03\rmax_steps = 500\r' >"$WORK/cr.scn"
expect "scenario with CR-only endings" 2 "cr.scn:1: .*CR at column" "$RLARM" train --scenario "$WORK/cr.scn" --out "$WORK/never"
printf 'tol = 0.03 \351\n' >"$WORK/latin1.scn"
expect "scenario with a Latin-1 byte" 2 "latin1.scn:1: .*0xE9" "$RLARM" train --scenario "$WORK/latin1.scn" --out "$WORK/never"

# ---- simulate: a non-finite state stops it; unbounded work is refused -------------------------
expect "simulate spinning up to infinity" 1 "step [0-9]*: the state is not finite" \
    "$RLARM" simulate --state 1,0,0,0 --torque 1e4,-1e4 --steps 100000 --dt 1 --substep 0.01
grep -qiE 'nan|inf' "$WORK/out" && fail "simulate printed a non-finite row"
expect "simulate: 1e6 steps of 2000 substeps" 2 "--steps: .*1e+08 substeps" \
    "$RLARM" simulate --state 1,0,0,0 --torque 0,0 --steps 1000000 --substep 0.00001

# ---- eval's default traces: a motion the scenario does not allow is left out, with a note -----
printf 'dest = 0.36, 0.20   # next to motion1'"'"'s tip\n' >"$WORK/d.scn"
"$RLARM" train --scenario "$WORK/d.scn" --cycles 1 --trials 20 --out "$WORK/d" >/dev/null 2>&1 ||
    fail "training with the moved destination failed"
expect "eval --out, motion1 not a start" 0 "note: motion1 is not a start" \
    "$RLARM" eval --tables "$WORK/d/tables.bin" --scenario "$WORK/d.scn" --out "$WORK/d"
[ -e "$WORK/d/trace_motion2.csv" ] && [ ! -e "$WORK/d/trace_motion1.csv" ] || fail "the traces are not motion2's alone"
expect "eval --trace motion1 named by the user" 2 "--trace: 'motion1' is not a start" \
    "$RLARM" eval --tables "$WORK/d/tables.bin" --scenario "$WORK/d.scn" --out "$WORK/d" --trace motion1

echo "inputs: OK: $n inputs (long, NUL, CR, BOM, non-ASCII lines; FIFO, device, folder as torques, tables, scenario; non-finite and unbounded simulate; a disallowed default trace): each taken whole or refused by name, no raw byte printed"
