#!/bin/sh
# mrprof.sh - where the instructions of one benchmark frame go: runs a
# bench harness (make bench-targets' tt-bench.elf) under the TCG plugin
# tools/qemu/mrcount.c with prof=WINDOW (exact executions per guest
# instruction address in that bench_begin/bench_end window) and sums them
#   func    per function symbol (arm-none-eabi-nm; inlined code counts
#           in the function it was inlined into), or
#   inline  per innermost source function (addr2line -i: the ELF needs
#           debug info, e.g. make BUILD=build-prof CORE_OPT='-O2 -g'), or
#   line    per source line (addr2line, innermost inline level),
# largest first, with the window's total.
#
#   mrprof.sh PLUGIN 'QEMU COMMAND' ELF [WINDOW [func|inline|line]]
#
# WINDOW: the bench case, from 0 in the harness's order (0: the sphere).
set -u
[ $# -ge 3 ] || { echo "usage: mrprof.sh PLUGIN 'QEMU COMMAND' ELF [WINDOW [func|inline|line]]"; exit 2; }
plugin=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
cmd=$2 elf=$3 win=${4:-0} mode=${5:-func}
T=${QEMU_TIMEOUT:-60}
NM=${ARM_NM:-arm-none-eabi-nm}
A2L=${ARM_ADDR2LINE:-arm-none-eabi-addr2line}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
a=$($NM "$elf" | awk '$3 == "bench_begin" { print "0x" $1 }')
b=$($NM "$elf" | awk '$3 == "bench_end" { print "0x" $1 }')
if [ -z "$a" ] || [ -z "$b" ]; then
    echo "mrprof: $elf has no bench_begin/bench_end"
    exit 1
fi
# shellcheck disable=SC2086
if ! timeout "$T" $cmd "$elf" -plugin "$plugin,start=$a,stop=$b,prof=$win,out=$tmp/win" \
    > "$tmp/out" 2> "$tmp/err"; then
    echo "mrprof: run failed:"
    tail -n 5 "$tmp/out" "$tmp/err"
    exit 1
fi
grep '^bench ' "$tmp/out" | sed -n "$((win + 1))p"
awk '$2 == "pc" { print $3, $5 }' "$tmp/win" > "$tmp/pcs"
[ -s "$tmp/pcs" ] || { echo "mrprof: no window $win"; exit 1; }
grep 'profile table full' "$tmp/win"

# hexadecimal to number (POSIX awk has no strtonum; addresses < 2^53)
HEX='function hex(s,   i, v) { v = 0; s = tolower(s); sub(/^0x/, "", s)
    for (i = 1; i <= length(s); i++) v = v * 16 + index("0123456789abcdef", substr(s, i, 1)) - 1
    return v }'

case $mode in
func)
    # function symbols (bit 0, the Thumb bit, cleared), then the pcs; a
    # pc belongs to the last symbol at or below it
    $NM -n --defined-only "$elf" | awk "$HEX"'$2 ~ /^[TtWw]$/ {
        a = hex($1); printf "%.0f S %s\n", a - a % 2, $3 }' > "$tmp/syms"
    awk "$HEX"'{ printf "%.0f P %s\n", hex($1), $2 }' "$tmp/pcs" >> "$tmp/syms"
    sort -k1,1n -k2,2r "$tmp/syms" |
        awk '$2 == "S" { f = $3; next } { n[f == "" ? "?" : f] += $3 }
             END { for (k in n) print n[k], k }' > "$tmp/sum"
    ;;
inline | line)
    awk '{ print $1 }' "$tmp/pcs" | $A2L -a -f -i -e "$elf" |
        awk -v mode="$mode" '
            /^0x/ { pc = $1; lvl = 0; next }
            { lvl++
              if (lvl == 1) fn = $0
              if (lvl == 2) { sub(/ \(discriminator.*/, ""); n = split($0, p, "/")
                  key[pc] = mode == "line" ? fn " " p[n] : fn } }
            END { for (k in key) print k, key[k] }' > "$tmp/map"
    awk "$HEX"'NR == FNR { k = hex($1); $1 = ""; m[k] = substr($0, 2); next }
         { pc = hex($1); n[pc in m ? m[pc] : "?"] += $2 }
         END { for (k in n) print n[k], k }' "$tmp/map" "$tmp/pcs" > "$tmp/sum"
    ;;
*)
    echo "mrprof: mode $mode: func, inline or line"
    exit 2
    ;;
esac
sort -k1,1nr "$tmp/sum" | awk '{ t += $1; l[NR] = $0 }
    END { printf "%12d  total\n", t
          for (i = 1; i <= NR; i++) { split(l[i], f, " "); s = l[i]; sub(/^[0-9]+ /, "", s)
              printf "%12d  %5.1f%%  %s\n", f[1], 100 * f[1] / t, s } }'
