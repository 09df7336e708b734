#!/bin/sh
# The core compiles without a warning under the project's warning flags
# (CORE_WARN, -Werror, nothing suppressed) at every optimization level a
# user may pick, on every compiler the project targets, and in the
# configurations the targets use: a board that builds core/*.c into its
# own firmware with -Wall -Wextra -Werror gets no error. Each line of the
# matrix: compiler, its flags, the optimization, the defines. clang (for
# Armv6-M the C code: MR_ASM_T1 and MR_SMUL64_T1 are GCC only) is checked
# when it is installed.
# Usage: check_flags.sh 'CORE_WARN flags' [jobs]
# Prints each failing combination with the command that reproduces it,
# then "check_flags: N combinations, N failed"; exits 1 on a failure.
W=$1
J=${2:-2}
cd "$(dirname "$0")/.." || exit 2
M0='arm-none-eabi-gcc -mcpu=cortex-m0plus -mthumb'
M3='arm-none-eabi-gcc -mcpu=cortex-m3 -mthumb'
M4='arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16'
RV='riscv64-unknown-elf-gcc -march=rv32imac -mabi=ilp32'
HOST='gcc'
CLANG='clang'
CLANG_M0='clang --target=thumbv6m-none-eabi -mcpu=cortex-m0plus'
CLANG_M3='clang --target=thumbv7m-none-eabi -mcpu=cortex-m3'
EXT='-DMR_CFG_RAYCAST=1 -DMR_CFG_PHONG=1 -DMR_CFG_AA=1'
K16='-DMR_CFG_STATE_SNAPSHOT=0 -DMR_VCACHE_SIZE=16 -DMR_GEOM_FAST=0'
tmp=$(mktemp -d) || exit 2
trap 'rm -rf "$tmp"' EXIT INT TERM
n=0
# compiler|optimization|defines
while IFS='|' read -r cc opt defs; do
    [ -n "$cc" ] || continue
    eval "c=\$$cc"
    command -v "${c%% *}" >/dev/null || continue
    n=$((n + 1))
    printf '%s\n' "$c $W $opt $defs" > "$tmp/$n.cmd"
done <<MATRIX
M0|-O0|
M0|-O1|
M0|-O2|
M0|-O3|
M0|-Os|
M0|-Og|
M0|-O2|$K16
M0|-O2 -fno-omit-frame-pointer|-DMR_ASM_T1=0
M0|-Os|-DMR_CFG_FORMATS=0x01 -DMR_MAX_LIGHTS=1
M3|-O2|
M3|-Os|
M3|-O3|
M3|-O2|$K16
M4|-O2|
M4|-Os|
RV|-O2|
RV|-Os|
RV|-O3|
HOST|-O0|$EXT
HOST|-O2|
HOST|-O2|$EXT
HOST|-O3|$EXT
HOST|-Os|
HOST|-O2|-DMR_SOFT_DIV=1 -DMR_MUL32_ONLY=1
HOST|-O2|-DMR_HW_DIV32=1
CLANG|-O2|$EXT
CLANG|-Os|
CLANG_M0|-O2|
CLANG_M0|-Os|
CLANG_M3|-O2|
MATRIX
i=1
while [ $i -le $n ]; do
    # each combination compiles every core file; J at a time
    (
        for f in core/*.c; do
            $(cat "$tmp/$i.cmd") -ffreestanding -Icore -c "$f" -o "$tmp/$i.o" \
                2>>"$tmp/$i.err" || echo "$f" >>"$tmp/$i.bad"
        done
    ) &
    if [ $((i % J)) -eq 0 ]; then wait; fi
    i=$((i + 1))
done
wait
bad=0
i=1
while [ $i -le $n ]; do
    if [ -s "$tmp/$i.bad" ]; then
        bad=$((bad + 1))
        echo "FAIL: $(cat "$tmp/$i.cmd") -ffreestanding -Icore -c $(head -1 "$tmp/$i.bad")"
        head -5 "$tmp/$i.err"
    fi
    i=$((i + 1))
done
echo "check_flags: $n combinations, $bad failed"
[ $bad -eq 0 ]
