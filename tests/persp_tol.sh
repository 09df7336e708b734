#!/bin/sh
# The affine fallback of the perspective path (MR_PERSP_FLAT_HALF_LSB,
# core/mr_config.h) stays within 1 level of 8-bit colour per channel of the
# build that never takes it: every frame of tests/scenes and the sphere,
# RGB888, full frame and 1-row bands, for the default (1) and the wider
# (2) fallback. Usage:
#   persp_tol.sh MR-COMPARE OUTDIR EXACT-RENDER RENDER [RENDER ...]
# (EXACT-RENDER: an mr-render built with MR_PERSP_FLAT_HALF_LSB=0)
cmp_tool=$1 out=$2 exact=$3
shift 3
mkdir -p "$out" || exit 1
pass=0 fail=0
for scn in tests/scenes/*.scn bench/sphere1472.scn; do
    name=$(basename "$scn" .scn)
    for band in 0 1; do
        opt=""
        [ "$band" -eq 0 ] || opt="--band $band"
        # shellcheck disable=SC2086
        if ! "$exact" "$scn" -o "$out/$name-exact.ppm" $opt >/dev/null 2>"$out/err.txt"; then
            echo "FAIL $name: the exact build does not render it: $(cat "$out/err.txt")"
            fail=$((fail + 1)); continue
        fi
        k=0
        for r in "$@"; do
            k=$((k + 1))
            # shellcheck disable=SC2086
            if ! "$r" "$scn" -o "$out/$name-$k.ppm" $opt >/dev/null 2>"$out/err.txt"; then
                echo "FAIL $name ($r): $(cat "$out/err.txt")"
                fail=$((fail + 1)); continue
            fi
            if "$cmp_tool" "$out/$name-exact.ppm" "$out/$name-$k.ppm" --max-diff 1 \
                >"$out/cmp.txt" 2>&1; then
                pass=$((pass + 1))
            else
                echo "FAIL $name band $band ($r): more than 1 level from the exact path:"
                cat "$out/cmp.txt"
                fail=$((fail + 1))
            fi
        done
    done
done
rm -f "$out"/*.ppm "$out/err.txt" "$out/cmp.txt"
echo "persp_tol: $pass passed, $fail failed"
[ "$fail" -eq 0 ] && [ "$pass" -gt 0 ]
