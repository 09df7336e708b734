#!/bin/sh
# cmp_builds.sh REF_RENDER NEW_RENDER [SCENE...]
# Renders every scene with both mr-render binaries in every pixel format,
# at full frame, 1-, 3- and 7-row bands, a 16-primitive bin, and --fast;
# compares the frames byte for byte. Prints a summary line; exit 1 on any
# difference (the differing cases are listed, up to 40).
# Default scenes: tests/scenes/*.scn, bench/*.scn, and the generated bench
# scenes in $BENCH_GEN (default build/bench, made by make bench) when present.
# Used for every performance step: a step is kept only when this says
# "0 different" against the build before it.
R=$1; N=$2; shift 2
[ -x "$R" ] && [ -x "$N" ] || { echo "usage: cmp_builds.sh REF NEW [SCENES]" >&2; exit 2; }
if [ $# -eq 0 ]; then
  set -- tests/scenes/*.scn bench/*.scn
  G=${BENCH_GEN:-build/bench}
  for f in $G/mesh10k.scn $G/wire.scn $G/lights.scn $G/fill.scn; do [ -f "$f" ] && set -- "$@" "$f"; done
fi
T=$(mktemp -d)
pass=0; fail=0; nd=0
for s in "$@"; do
  for cfg in "rgb565" "rgb888" "rgb565be" "rgb332" "gray4" "mono1" \
             "rgb565 --band 1" "rgb565 --band 3" "rgb565 --band 7" "rgb888 --band 1" \
             "rgb565 --band 7 --bin 16" "rgb888 --bin 16" "rgb565 --fast" "rgb565 --band 1 --fast"; do
    set -- $cfg; f=$1; shift
    "$R" "$s" -o $T/a.ppm --format $f "$@" >/dev/null 2>$T/ea; ra=$?
    "$N" "$s" -o $T/b.ppm --format $f "$@" >/dev/null 2>$T/eb; rb=$?
    if [ $ra -ne $rb ]; then fail=$((fail+1)); [ $nd -lt 40 ] && echo "DIFF exit $ra/$rb: $s $f $*"; nd=$((nd+1)); continue; fi
    [ $ra -ne 0 ] && { pass=$((pass+1)); continue; }
    if cmp -s $T/a.ppm $T/b.ppm; then pass=$((pass+1)); else fail=$((fail+1)); [ $nd -lt 40 ] && echo "DIFF: $s $f $*"; nd=$((nd+1)); fi
  done
done
rm -rf $T
echo "cmp_builds: $pass identical, $fail different"
[ $fail -eq 0 ]
