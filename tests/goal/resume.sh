#!/bin/sh
# resume.sh RLARM-GOAL RLARM DIR - the goal preset's checkpoint and --resume: 6 cycles
# in one run, and 3 cycles then --resume to 6, give the same tables and log (but the
# wall_s column); the destinations' draws come from the checkpointed generator. And
# each build refuses the other's tables, saying whose they are.
set -e
bin=$1
plain=$2
dir=$3
rm -rf "$dir"
"$bin" train --cycles 6 --trials 500 --checkpoint-every 3 --seed 4 --out "$dir/a" >/dev/null
"$bin" train --cycles 3 --trials 500 --checkpoint-every 3 --seed 4 --out "$dir/b" >/dev/null
"$bin" train --cycles 6 --resume --out "$dir/b" >/dev/null
cmp "$dir/a/tables.bin" "$dir/b/tables.bin"
cut -d, -f1-10 "$dir/a/log.csv" > "$dir/a.csv"
cut -d, -f1-10 "$dir/b/log.csv" > "$dir/b.csv"
cmp "$dir/a.csv" "$dir/b.csv"
echo "goal resume: 3 + 3 cycles give the tables and log of 6"
"$bin" train --cycles 1 --trials 50 --size 1024 --out "$dir/g" >/dev/null
"$plain" train --cycles 1 --trials 50 --out "$dir/p" >/dev/null
refused() { # refused WANT COMMAND...: exit 2 and a message with WANT
    want=$1
    shift
    if "$@" >/dev/null 2>"$dir/err"; then echo "goal: '$*' accepted the other build's tables" >&2; exit 1; fi
    grep -q "$want" "$dir/err" || { echo "goal: '$*' said: $(cat "$dir/err")" >&2; exit 1; }
}
refused "with goal inputs (build/rlarm-goal's)" "$plain" eval --tables "$dir/g/tables.bin"
refused "without goal inputs (build/rlarm's)" "$bin" eval --tables "$dir/p/tables.bin"
echo "goal tables: each build refuses the other's, naming it"
