#!/bin/sh
# resume.sh RLARM-GOAL DIR - the goal preset's checkpoint and --resume: 6 cycles in
# one run, and 3 cycles then --resume to 6, give the same tables and log (but the
# wall_s column); the destinations' draws come from the checkpointed generator.
set -e
bin=$1
dir=$2
rm -rf "$dir"
"$bin" train --cycles 6 --trials 500 --checkpoint-every 3 --seed 4 --out "$dir/a" >/dev/null
"$bin" train --cycles 3 --trials 500 --checkpoint-every 3 --seed 4 --out "$dir/b" >/dev/null
"$bin" train --cycles 6 --resume --out "$dir/b" >/dev/null
cmp "$dir/a/tables.bin" "$dir/b/tables.bin"
cut -d, -f1-10 "$dir/a/log.csv" > "$dir/a.csv"
cut -d, -f1-10 "$dir/b/log.csv" > "$dir/b.csv"
cmp "$dir/a.csv" "$dir/b.csv"
echo "goal resume: 3 + 3 cycles give the tables and log of 6"
