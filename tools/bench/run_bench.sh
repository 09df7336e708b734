#!/bin/sh
# run_bench.sh BUILD DOC - the benchmark table (make bench).
# For each scene and band height (full frame, 10 rows, 1 row), RGB565:
#   instructions per frame  callgrind, collecting only inside mr_next_band
#                           (the core's geometry passes, clears and raster;
#                           scene parsing and the host's PPM conversion in
#                           the flush callback are outside it)
#   geometry / clear / raster  inclusive costs of the draw callback
#                           (mr_scene_draw: the scene's GL calls, transform,
#                           lighting, binning), of mr_raster_clear, and the
#                           rest
#   covered pixels          pixels equal in two renders with different clear
#                           colours; per triangle = per triangle submitted
#   RAM                     sizeof(mr_ctx) + colour and depth band +
#                           bin high-water mark (mr_get_stats)
# Nothing is special-cased for these scenes: mr-render is the ordinary
# simulator, the core the ordinary library of $(BUILD).
set -e
B=$1
DOC=$2
if [ -z "${BENCH_SPHERE}" ] || [ ! -f "${BENCH_SPHERE}" ]; then
    echo "bench: the sphere benchmark scene is missing: put sphere1472.scn and .obj into bench/" >&2
    echo "       (or ../shared/bench/), or name it with make bench BENCH_SPHERE=PATH" >&2
    exit 1
fi
R=$B/mr-render
T=$B/bench
mkdir -p $T
CTX=$($B/mr-bench-info | awk '/^ctx/{print $2}')
CC_VER=$(${CC:-cc} --version | head -1)
DATE=$(date -u +%Y-%m-%d)
SCENES="${BENCH_SPHERE} $T/fill.scn $T/mesh10k.scn $T/wire.scn $T/lights.scn"
TAB=$T/table.md
: > $TAB
printf '%-10s %5s %10s %8s %8s %9s %9s %9s %7s %7s %6s %7s\n' scene band instr/frm instr/px instr/tri geometry clear raster pixels tris passes RAM_B
NSC=$(echo $SCENES | wc -w); ISC=0
for s in $SCENES; do
    n=$(basename $s .scn)
    ISC=$((ISC + 1))
    # progress on stderr: callgrind takes seconds per run
    echo "bench: scene $ISC/$NSC: $n (full, 10-row and 1-row bands under callgrind)" >&2
    W=$(awk '$1=="size"{print $2}' $s); H=$(awk '$1=="size"{print $3}' $s)
    W=${W:-320}; H=${H:-240}
    # covered pixels: render with two clear colours
    d=$(dirname $s)
    sed 's/^clear .*/clear 0 0 0/' $s > $d/.bench_c0.scn
    sed 's/^clear .*/clear 1 0 1/' $s > $d/.bench_c1.scn
    grep -q '^clear' $s || { echo 'clear 1 0 1' > $d/.bench_c1.scn; cat $s >> $d/.bench_c1.scn; }
    $R $d/.bench_c0.scn -o $T/c0.ppm --format rgb888 >/dev/null
    $R $d/.bench_c1.scn -o $T/c1.ppm --format rgb888 >/dev/null
    PX=$($B/mr-bench-px $T/c0.ppm $T/c1.ppm)
    rm -f $d/.bench_c0.scn $d/.bench_c1.scn
    for band in $H 10 1; do
        lab=$band; [ $band = $H ] && lab=full
        valgrind --tool=callgrind --toggle-collect=mr_next_band \
            --callgrind-out-file=$T/cg.$n.$lab $R $s -o $T/$n.$lab.ppm --format rgb565 \
            --band $band >/dev/null 2>&1
        ann=$(callgrind_annotate --inclusive=yes --threshold=100 $T/cg.$n.$lab 2>/dev/null)
        TOT=$(echo "$ann" | awk '/PROGRAM TOTALS/{gsub(",","",$1); print $1}')
        GEO=$(echo "$ann" | awk '/:mr_scene_draw /{gsub(",","",$1); print $1; exit}')
        CLR=$(echo "$ann" | awk '/:mr_raster_clear /{gsub(",","",$1); print $1; exit}')
        GEO=${GEO:-0}; CLR=${CLR:-0}
        st=$($R $s -o $T/st.ppm --format rgb565 --band $band --stats)
        TRI=$(echo "$st" | sed 's/.*prims in \([0-9]*\).*/\1/')
        HIGH=$(echo "$st" | sed 's/.*bin high \([0-9]*\) bytes.*/\1/')
        PASS=$(echo "$st" | sed 's/.*passes \([0-9]*\),.*/\1/')
        RAM=$((CTX + W * band * 2 * 2 + HIGH))
        RAS=$((TOT - GEO - CLR))
        line=$(awk -v n=$n -v l=$lab -v t=$TOT -v p=$PX -v tr=$TRI -v g=$GEO -v c=$CLR -v r=$RAS \
            -v pa=$PASS -v ram=$RAM 'BEGIN{printf "%-10s %5s %10d %8.1f %8.0f %9d %9d %9d %7d %7d %6d %7d", n, l, t, (p>0?t/p:0), (tr>0?t/tr:0), g, c, r, p, tr, pa, ram}')
        echo "$line"
        echo "| $n | $lab | $(echo $TOT | sed ':a;s/\B[0-9]\{3\}\>/,&/;ta') | $(awk -v t=$TOT -v p=$PX 'BEGIN{printf "%.1f", (p>0?t/p:0)}') | $(awk -v t=$TOT -v p=$TRI 'BEGIN{printf "%.0f", (p>0?t/p:0)}') | $GEO | $CLR | $RAS | $PX | $TRI | $PASS | $RAM |" >> $TAB
    done
done
# The 24 KB configuration: 10-row bands, the bin what is left of 24,576 bytes.
echo "bench: 24 KB configuration (sphere, 10-row bands, small bin)" >&2
BS=${BENCH_SPHERE}
BINB=$(((24576 - CTX - 320 * 10 * 4) / 4 * 4))
valgrind --tool=callgrind --toggle-collect=mr_next_band --callgrind-out-file=$T/cg.24k \
    $R $BS -o $T/24k.ppm --format rgb565 --band 10 --bin-bytes $BINB >/dev/null 2>&1
TOT24=$(callgrind_annotate $T/cg.24k 2>/dev/null | awk '/PROGRAM TOTALS/{gsub(",","",$1); print $1}')
st=$($R $BS -o $T/st.ppm --format rgb565 --band 10 --bin-bytes $BINB --stats)
PASS24=$(echo "$st" | sed 's/.*passes \([0-9]*\),.*/\1/')
RAM24=$((CTX + 320 * 10 * 4 + BINB))
echo "24 KB configuration (sphere, 10-row bands, bin $BINB bytes): $TOT24 instructions, $PASS24 passes, RAM $RAM24 bytes"
# The wider affine fallback (MR_PERSP_FLAT_HALF_LSB=2, core/mr_config.h): not
# the default; BENCH_TOL_RENDER names an mr-render built with it.
TOLTAB=$T/tol.md
: > $TOLTAB
if [ -n "${BENCH_TOL_RENDER}" ]; then
    echo "bench: MR_PERSP_FLAT_HALF_LSB=2 (sphere and lights, full, 10-row, 1-row, 24 KB)" >&2
    for s in $BS $T/lights.scn; do
        n=$(basename $s .scn)
        for band in 240 10 1 24k; do
            lab=$band; opt="--band $band"
            [ $band = 240 ] && lab=full
            [ $band = 24k ] && { [ $n = lights ] && continue; opt="--band 10 --bin-bytes $BINB"; lab="10, 24 KB"; }
            # shellcheck disable=SC2086
            valgrind --tool=callgrind --toggle-collect=mr_next_band \
                --callgrind-out-file=$T/cg.tol $BENCH_TOL_RENDER $s -o $T/tol.ppm \
                --format rgb565 $opt >/dev/null 2>&1
            TT=$(callgrind_annotate $T/cg.tol 2>/dev/null | awk '/PROGRAM TOTALS/{gsub(",","",$1); print $1}')
            # shellcheck disable=SC2086
            valgrind --tool=callgrind --toggle-collect=mr_next_band \
                --callgrind-out-file=$T/cg.tol1 $R $s -o $T/tol.ppm \
                --format rgb565 $opt >/dev/null 2>&1
            T1=$(callgrind_annotate $T/cg.tol1 2>/dev/null | awk '/PROGRAM TOTALS/{gsub(",","",$1); print $1}')
            echo "MR_PERSP_FLAT_HALF_LSB=2: $n $lab: $TT instructions (default $T1)"
            echo "| $n | $lab | $(echo $T1 | sed ':a;s/\B[0-9]\{3\}\>/,&/;ta') | $(echo $TT | sed ':a;s/\B[0-9]\{3\}\>/,&/;ta') | $(awk -v a=$T1 -v b=$TT 'BEGIN{printf "%+.1f %%", (b-a)*100/a}') |" >> $TOLTAB
        done
    done
fi
SPI=$(awk 'BEGIN{printf "%.2f", 320*240*2*8/62.5e6*1e3}')
echo "SPI wire time of a 320x240 RGB565 frame at 62.5 MHz: $SPI ms"
{
echo "# Performance"
echo
echo "Generated by \`make bench\` (tools/bench/run_bench.sh) on $DATE with $CC_VER, core -O2, x86-64."
echo "Instructions are callgrind's, counted only inside \`mr_next_band\` (geometry passes, clears,"
echo "rasterization; not scene parsing, not the host's PPM conversion), RGB565, per frame."
echo "Geometry = the draw callback (\`mr_scene_draw\`: the scene's GL calls, transform, lighting,"
echo "binning); clear = \`mr_raster_clear\`; raster = the rest. Covered pixels = pixels equal in two"
echo "renders with different clear colours. RAM = sizeof(mr_ctx) ($CTX bytes) + colour and depth band"
echo "(W x rows x 2 bytes each) + the bin high-water mark of the frame."
echo
echo "| scene | band | instr/frame | instr/px | instr/tri | geometry | clear | raster | pixels | tris | passes | RAM bytes |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
cat $TAB
echo
echo "24 KB configuration (sphere, 10-row bands, bin of $BINB bytes so that context + bands + bin"
echo "= $RAM24 bytes): $TOT24 instructions per frame in $PASS24 geometry pass(es)."
echo
echo "SPI wire time of a 320x240 RGB565 frame at 62.5 MHz: $SPI ms."
echo
if [ -s $TOLTAB ]; then
echo "With the wider affine fallback of the perspective path, MR_PERSP_FLAT_HALF_LSB=2"
echo "(core/mr_config.h; not the default: pixels within 1 level of the exact path and of the"
echo "default, conformance PSNR up to 0.3 dB lower; make test-persp-tol checks it):"
echo
echo "| scene | band | default | MR_PERSP_FLAT_HALF_LSB=2 | change |"
echo "|---|---|---|---|---|"
cat $TOLTAB
echo
fi
if [ -f docs/performance-notes.md ]; then cat docs/performance-notes.md; fi
} > $DOC
echo "wrote $DOC"
