#!/bin/sh
# bench.sh - the report of `make bench-targets`: instructions per frame,
# counted exactly by the TCG plugin tools/qemu/mrcount.c between the
# harness's bench_begin() and bench_end() (tests/targets/tt_main.c, bench
# mode: one mr_render_frame per case, the scene's draw calls included, a
# flush callback that does nothing).
#
#   bench.sh PLUGIN LABEL 'QEMU COMMAND' ELF [LABEL 'QEMU COMMAND' ELF ...]
#
# Each ELF runs twice; the two counts must be identical (else FAIL).
set -u
plugin=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
shift
T=${QEMU_TIMEOUT:-30}
NM=${ARM_NM:-arm-none-eabi-nm}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
labels=""
status=0

while [ $# -ge 3 ]; do
    label=$1 cmd=$2 elf=$3
    shift 3
    a=$($NM "$elf" | awk '$3 == "bench_begin" { print "0x" $1 }')
    b=$($NM "$elf" | awk '$3 == "bench_end" { print "0x" $1 }')
    if [ -z "$a" ] || [ -z "$b" ]; then
        echo "bench: $elf has no bench_begin/bench_end"
        exit 1
    fi
    for run in 1 2; do
        # shellcheck disable=SC2086
        if ! timeout "$T" $cmd "$elf" -plugin "$plugin,start=$a,stop=$b,out=$tmp/$label.$run.win" \
            > "$tmp/$label.$run.out" 2> "$tmp/$label.$run.err"; then
            echo "bench: $label run $run failed:"
            tail -n 5 "$tmp/$label.$run.out" "$tmp/$label.$run.err"
            exit 1
        fi
    done
    if ! cmp -s "$tmp/$label.1.win" "$tmp/$label.2.win"; then
        echo "FAIL: $label: the two runs counted different numbers of instructions"
        status=1
    fi
    # "bench CASE FMT WxH band R passes P ..." paired with "window N insns C"
    grep '^bench ' "$tmp/$label.1.out" > "$tmp/$label.cases"
    grep '^mrcount: window' "$tmp/$label.1.win" > "$tmp/$label.counts"
    paste -d ' ' "$tmp/$label.cases" "$tmp/$label.counts" |
        awk -v l="$label" '{ print $2 "|" $3 "|" $4, l, $(NF), $8, $6 }' >> "$tmp/all"
    labels="$labels $label"
done

echo "Instructions per frame (exact counts of a QEMU TCG plugin; no cycle model:"
echo "QEMU does not model wait states, multiplier latency or branch penalties)."
echo "m0-16k / m3-16k: core built with -DMR_CFG_STATE_SNAPSHOT=0 -DMR_VCACHE_SIZE=16 -DMR_GEOM_FAST=0,"
echo "2.5 KiB band + 6 KiB bin (what fits a 16 KiB part; m0-16k on the microbit);"
echo "m0 / m3: default build, 8 KiB band + 32 KiB bin (m0: lm3s6965evb -cpu cortex-m0)."
echo "Cortex-M0 builds are -mcpu=cortex-m0plus (Armv6-M). (passes/band): geometry passes"
echo "per frame / rows per band."
awk -v labels="$labels" '
    function commas(n,   s) { s = ""; while (length(n) > 3) { s = "," substr(n, length(n) - 2) s; n = substr(n, 1, length(n) - 3) } return n s }
    { key[$1] = 1; n[$1 SUBSEP $2] = $3; p[$1 SUBSEP $2] = $4; r[$1 SUBSEP $2] = $5
      if (!($1 in order)) { order[$1] = ++nk; keys[nk] = $1 } }
    END {
        nl = split(labels, L, " ")
        printf "%-28s", "case"
        for (i = 1; i <= nl; i++) printf "  %26s", L[i] " (passes/band)"
        printf "\n"
        for (k = 1; k <= nk; k++) {
            c = keys[k]; gsub(/\|/, " ", c); printf "%-28s", c
            for (i = 1; i <= nl; i++) {
                j = keys[k] SUBSEP L[i]
                if (j in n) printf "  %15s (%3d/%3d)", commas(n[j]), p[j], r[j]
                else printf "  %26s", "-"
            }
            printf "\n"
        }
    }' "$tmp/all"
[ $status -eq 0 ] && echo "bench: every count repeated exactly on a second run"
exit $status
