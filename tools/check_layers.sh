#!/bin/sh
# check_layers.sh - the trainer's layer rule (README "Layout"), run by make check.
#
#   sim < learn < io < app
#
# A file in trainer/L/ may include the public headers of the core (include/),
# system headers, and trainer headers of its own layer and the layers below it,
# always as "layer/name.h". The library layers (sim, learn, io) do not talk to the
# terminal (stdout, stderr, printf, puts, perror) and do not end the process
# (exit, abort): they return status codes and messages, and app/ prints them.
# Exit 0 when every file keeps the rule, else 1 with one line per breach.
cd "$(dirname "$0")/.." || exit 2
LAYERS="sim learn io app"
rank() {
    r=0
    for l in $LAYERS; do
        [ "$l" = "$1" ] && { echo $r; return; }
        r=$((r + 1))
    done
    echo -1
}
bad=0
files=0
for dir in trainer/*/; do
    layer=$(basename "$dir")
    own=$(rank "$layer")
    if [ "$own" -lt 0 ]; then
        echo "check-layers: $dir is not a layer (allowed: $LAYERS)"
        bad=1
        continue
    fi
    for f in "$dir"*.c "$dir"*.h; do
        [ -e "$f" ] || continue
        files=$((files + 1))
        # every quoted include: "layer/name.h" (rank <= own) or a core header
        for inc in $(sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*"\([^"]*\)".*/\1/p' "$f"); do
            case "$inc" in
            */*)
                l=${inc%%/*}
                r=$(rank "$l")
                if [ "$r" -lt 0 ] || [ ! -f "trainer/$inc" ]; then
                    echo "check-layers: $f includes \"$inc\": no such trainer header"
                    bad=1
                elif [ "$r" -gt "$own" ]; then
                    echo "check-layers: $f ($layer) includes \"$inc\" ($l): a lower layer reaches up"
                    bad=1
                fi
                ;;
            *)
                if [ ! -f "include/$inc" ]; then
                    echo "check-layers: $f includes \"$inc\": trainer headers are included as \"layer/$inc\""
                    bad=1
                fi
                ;;
            esac
        done
        if [ "$layer" != app ]; then
            # comments stripped (a comment may name stderr), then the terminal and exits
            hits=$(sed 's://.*$::; s:/\*.*\*/::g' "$f" |
                grep -nE '\b(printf|puts|putchar|perror|exit|abort)[[:space:]]*\(|\bstd(out|err)\b')
            if [ -n "$hits" ]; then
                echo "$hits" | sed "s|^|check-layers: $f ($layer, a library layer) prints or exits: line |"
                bad=1
            fi
        fi
    done
done
[ $bad -eq 0 ] && echo "check-layers: $files files in $LAYERS: every include points down, only app/ prints or exits"
exit $bad
