# The core on small targets: cross builds, code size, the no-heap /
# no-float proof, bit-exactness under QEMU and instruction counts.
#   make xlibs            the core for every target (warning-free: -Werror)
#   make size             flash/RAM per core module and target, sizeof(mr_ctx),
#                         and the RAM of the EK-LM3S6965 and 16 KB harness builds
#   make check-noheap     no malloc/free/_sbrk and no float helper (on the
#                         M4F no FPU arithmetic) in the core, on every target
#   make test-targets     test frames on Cortex-M0 (lm3s6965evb -cpu cortex-m0,
#                         and the 16 KiB microbit), M3 (mps2-an385), M4F
#                         (mps2-an386), RV32 (virt), big-endian MIPS (qemu-mips)
#                         and the EK-LM3S6965 OLED == the host's, byte for byte
#   make [SCENE=f.scn] qemu-check   only the EK-LM3S6965 part of test-targets
#                         (OLED captures == mr-render --board / mr-run --dry-run)
#   make bench-targets    instructions per frame on M0 and M3 (TCG plugin)
#   make bench-profile    one case's instructions per function (see below)
# Everything lands in $(BUILD)/targets/<target>/.

RV_PREFIX ?= riscv64-unknown-elf-
MIPS_PREFIX ?= mips-linux-gnu-
QEMU_RV32 ?= qemu-system-riscv32
QEMU_MIPS ?= qemu-mips

# ---------------- the targets ----------------
# <t>_XC: CROSS_COMPILE of the core build; <t>_ARCH: its TARGET_CFLAGS;
# <t>_DEFS: its MR_DEFS (core configuration; the harness uses the same);
# <t>_HARCH: flags of the harness build; <t>_RT: runtime sources;
# <t>_LD/_LIBS: link; <t>_RAM: the harness's RAM budget (band / bin bytes);
# <t>_RUN: the QEMU command. All but m0-16k and m3-16k use the default
# configuration. The two 16k builds are what a 16 KiB part needs (no state
# snapshot, a 16-entry vertex cache: half the context; no MR_GEOM_FAST:
# its stack does not fit the microbit's 2.5 KiB) with a 16 KiB
# budget: m0-16k runs on the microbit (a real 16 KiB Cortex-M0), m3-16k
# only for the like-for-like instruction counts. m0 runs on lm3s6965evb
# with -cpu cortex-m0 (QEMU's Cortex-M0 model, 64 KiB of RAM).
XTARGETS := m0 m0-16k m3 m4f rv32 mips
XSIZE_TARGETS := m0 m3 m4f rv32
CFG_16K := -DMR_CFG_STATE_SNAPSHOT=0 -DMR_VCACHE_SIZE=16 -DMR_GEOM_FAST=0
RAM_16K := -DTT_BAND_BYTES=2560 -DTT_BIN_BYTES=6144
# the budget of the default-configuration benchmarks (fits 64 KiB)
RAM_BENCH := -DTT_BAND_BYTES=8192 -DTT_BIN_BYTES=32768
SEMI_RUN := -semihosting -nographic -monitor none -serial null -kernel
CM_RT := boards/qemu/cm_startup.c boards/qemu/semihost.c boards/qemu/mini_libc.c
RV_RT := boards/qemu/rv_start.S boards/qemu/rv_trap.c boards/qemu/semihost.c \
	boards/qemu/mini_libc.c
cm_ld = -nostdlib -Lboards/qemu -Tboards/qemu/$1.ld -Wl,--gc-sections

m0_XC := $(ARM_PREFIX)
m0_ARCH := -mcpu=cortex-m0plus -mthumb
m0_HARCH := $(m0_ARCH) -ffreestanding -DTT_SEMIHOST
m0_RT := $(CM_RT)
m0_LD := $(call cm_ld,lm3s6965)
m0_LIBS := -lgcc
m0_RAM := $(RAM_BENCH)
m0_RUN := $(QEMU_ARM) -M lm3s6965evb -cpu cortex-m0 $(SEMI_RUN)

$(foreach v,XC ARCH HARCH RT LIBS,$(eval m0-16k_$v := $$(m0_$v)))
m0-16k_DEFS := $(CFG_16K)
m0-16k_TB_SCN = $(TB_SCN_16K)
m0-16k_TB_LIST := tb_list_16k
m0-16k_LD := $(call cm_ld,microbit) -Wl,--defsym=__stack_size=2560
m0-16k_RAM := $(RAM_16K) -DTT_SMALL
m0-16k_RUN := $(QEMU_ARM) -M microbit $(SEMI_RUN)

m3_XC := $(ARM_PREFIX)
m3_ARCH := -mcpu=cortex-m3 -mthumb
m3_HARCH := $(m3_ARCH) -ffreestanding -DTT_SEMIHOST
m3_RT := $(CM_RT)
m3_LD := $(call cm_ld,mps2)
m3_LIBS := -lgcc
m3_RAM := -DTT_BAND_BYTES=8192 -DTT_BIN_BYTES=65536
m3_BENCH_RAM := $(RAM_BENCH)
m3_TB_SCN = $(TB_SCN_BIG)
m3_TB_LIST := tb_list_big
m3_RUN := $(QEMU_ARM) -M mps2-an385 $(SEMI_RUN)

$(foreach v,XC ARCH HARCH RT LD LIBS RUN,$(eval m3-16k_$v := $$(m3_$v)))
m3-16k_DEFS := $(CFG_16K)
m3-16k_TB_SCN = $(TB_SCN_16K)
m3-16k_TB_LIST := tb_list_16k
m3-16k_RAM := $(RAM_16K)

m4f_XC := $(ARM_PREFIX)
m4f_ARCH := -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard
m4f_HARCH := $(m4f_ARCH) -ffreestanding -DTT_SEMIHOST
m4f_RT := $(CM_RT)
m4f_LD := $(call cm_ld,mps2)
m4f_LIBS := -lgcc
m4f_RAM := -DTT_BAND_BYTES=32768 -DTT_BIN_BYTES=16384
m4f_RUN := $(QEMU_ARM) -M mps2-an386 $(SEMI_RUN)

rv32_XC := $(RV_PREFIX)
rv32_ARCH := -march=rv32imac -mabi=ilp32
rv32_HARCH := $(rv32_ARCH) -ffreestanding -DTT_SEMIHOST
rv32_RT := $(RV_RT)
rv32_LD := -nostdlib -Tboards/qemu/virt.ld -Wl,--gc-sections -Wl,--no-warn-rwx-segments
rv32_LIBS := -lgcc
rv32_RAM := -DTT_BAND_BYTES=4096 -DTT_BIN_BYTES=32768
rv32_RUN := $(QEMU_RV32) -M virt -bios none $(SEMI_RUN)

mips_XC := $(MIPS_PREFIX)
mips_ARCH :=
mips_HARCH := -static
mips_RT :=
mips_LD := -static
mips_LIBS :=
mips_RAM := -DTT_BAND_BYTES=65536 -DTT_BIN_BYTES=16384
mips_RUN := $(QEMU_MIPS)

xlib = $(XLIB_DIR)/$1/libmicroraster.a

# ---------------- the core for each target ----------------
# The top-level cross build itself (make CROSS_COMPILE=... TARGET_CFLAGS=...
# lib), one output folder per target.
$(XLIB_DIR)/%/libmicroraster.a: $(CORE_SRC) $(wildcard core/*.h) Makefile
	@echo "  XLIB    $@"
	$(Q)$(MAKE) --no-print-directory BUILD=$(XLIB_DIR)/$* CROSS_COMPILE=$($*_XC) \
		TARGET_CFLAGS='$($*_ARCH)' MR_DEFS='$($*_DEFS)' lib

.PHONY: xlibs size check-noheap test-targets qemu-check bench-targets
xlibs: $(foreach t,$(XTARGETS),$(call xlib,$t))

# ---------------- scenes compiled to C ----------------
# Tests: the core's test scenes (tests/scenes), tests/targets/scenes and
# the benchmark sphere (when it can be found). Benchmarks: the sphere,
# bench/fill.scn and two test scenes.
BENCH_SCN ?= $(firstword $(wildcard bench/sphere1472.scn tests/bench/sphere1472.scn \
	../shared/bench/sphere1472.scn))
TT_SCN := $(sort $(wildcard tests/scenes/*.scn)) $(sort $(wildcard tests/targets/scenes/*.scn)) \
	$(BENCH_SCN)
# The other benchmark scenes of make bench (bench/*.scn with the meshes
# mr-bench-gen writes into $(BUILD)/bench, mk/70-bench.mk): lights and wire
# everywhere; the 10,752-triangle mesh10k (195 KB of const arrays) only on
# the M3 (mps2: 4 MiB of flash; the M0 machines have 256 KiB).
TB_DIR := $(BUILD)/bench# = BENCH_DIR of mk/70-bench.mk (included later)
TB_GEN := $(TB_DIR)/lights.scn $(TB_DIR)/wire.scn
TB_BIG := $(TB_DIR)/mesh10k.scn
$(TB_GEN) $(TB_BIG): $(TB_DIR)/.inputs ;
# The 16 KiB builds (a 6 KiB bin: lights and wire would take hundreds of
# geometry passes) run the sphere, fill and two test scenes.
TB_SCN_16K := $(BENCH_SCN) $(wildcard bench/fill.scn) tests/targets/scenes/lit.scn \
	tests/targets/scenes/oled.scn
TB_SCN := $(TB_SCN_16K) $(TB_GEN)
TB_SCN_BIG := $(TB_SCN) $(TB_BIG)
tt_name = tt_$(subst -,_,$(basename $(notdir $1)))
TT_NAMES := $(foreach s,$(TT_SCN),$(call tt_name,$s))
$(if $(filter-out 1,$(foreach n,$(TT_NAMES),$(words $(filter $n,$(TT_NAMES))))),\
	$(error tests/targets: two test scenes have the same file name: $(TT_SCN)))

# 256 KiB of flash (m0) hold six scenes at a time (meshes a group shares
# are stored once): m0 runs one harness per group of six.
TT_GROUP_FIRST := 1 7 13 19 25 31 37 43 49 55 61 67
TT_GROUP_LAST := 6 12 18 24 30 36 42 48 54 60 66 72
tt_group = $(wordlist $(word $1,$(TT_GROUP_FIRST)),$(word $1,$(TT_GROUP_LAST)),$(TT_SCN))
TT_GROUPS := $(foreach i,1 2 3 4 5 6 7 8 9 10 11 12,$(if $(call tt_group,$i),$i))
$(if $(wordlist 73,9999,$(TT_SCN)),$(error tests/targets: more than 72 test scenes: extend TT_GROUP_FIRST/LAST))

define tt_scene_rule
$(XLIB_DIR)/scenes/$(call tt_name,$1).c: $1 $(wildcard $(dir $1)*.obj) $(SCENE2C)
	@mkdir -p $$(@D)
	@echo "  SCENE2C $$@"
	$(Q)$(SCENE2C) $1 -o $$@ --name $(call tt_name,$1)
endef
$(foreach s,$(sort $(TT_SCN) $(TB_SCN_BIG)),$(eval $(call tt_scene_rule,$s)))

# The list tt_main.c walks: $1 = scene files
define tt_list
	@mkdir -p $(@D)
	$(Q){ echo '/* generated by mk/60-targets.mk: the scenes of tt_main.c */'; \
	  echo '#include "mr_cscene.h"'; \
	  for n in $(foreach s,$1,$(call tt_name,$s)); do \
	    echo "extern const mr_cscene $$n;"; done; \
	  echo 'extern const mr_cscene *const tt_scenes[];'; \
	  printf 'const mr_cscene *const tt_scenes[] = {'; \
	  for n in $(foreach s,$1,$(call tt_name,$s)); do printf '&%s, ' $$n; done; \
	  echo '0};'; } > $@
endef
$(XLIB_DIR)/scenes/tt_list.c: $(TT_SCN) mk/60-targets.mk
	$(call tt_list,$(TT_SCN))
$(XLIB_DIR)/scenes/tb_list.c: $(TB_SCN) mk/60-targets.mk
	$(call tt_list,$(TB_SCN))
$(XLIB_DIR)/scenes/tb_list_16k.c: $(TB_SCN_16K) mk/60-targets.mk
	$(call tt_list,$(TB_SCN_16K))
$(XLIB_DIR)/scenes/tb_list_big.c: $(TB_SCN_BIG) mk/60-targets.mk
	$(call tt_list,$(TB_SCN_BIG))
define tt_group_list_rule
$(XLIB_DIR)/scenes/tt_list_$1.c: $(call tt_group,$1) mk/60-targets.mk
	$$(call tt_list,$(call tt_group,$1))
endef
$(foreach g,$(TT_GROUPS),$(eval $(call tt_group_list_rule,$g)))

# ---------------- harness builds ----------------
TT_SRC := tests/targets/tt_main.c boards/demo/mr_demo.c
TT_CFLAGS := $(CORE_WARN) -O2 -ffunction-sections -fdata-sections \
	-fno-tree-loop-distribute-patterns -Icore -Iboards/demo -Iboards/qemu -Itools/qemu
TT_DEPS := $(TT_SRC) $(wildcard boards/qemu/*) tools/qemu/mr_cscene.h \
	boards/demo/mr_demo.h $(wildcard core/*.h)
# objects of a scene list for target $1
tt_objs = $(foreach s,$2,$(XLIB_DIR)/$1/scenes/$(call tt_name,$s).o) $(XLIB_DIR)/$1/scenes/$3.o

# $1 = target, $2 = output, $3 = extra flags
define tt_build
	@echo "  TT-LD   $@"
	$(Q)$($1_XC)gcc $(TT_CFLAGS) $($1_DEFS) $($1_HARCH) -DTT_TARGET='"$1"' $3 $(TT_SRC) \
		$(filter %.o,$^) $($1_RT) $($1_LD) $(call xlib,$1) $($1_LIBS) -o $2
endef

# every target's scene list (tt.elf) and list source
$(foreach t,$(XTARGETS) m3-16k,$(eval $t_SCN := $(TT_SCN))$(eval $t_LIST := tt_list))

define tt_target_rules
$(XLIB_DIR)/$1/scenes/%.o: $(XLIB_DIR)/scenes/%.c tools/qemu/mr_cscene.h $(wildcard core/*.h)
	@mkdir -p $$(@D)
	$(Q)$($1_XC)gcc $(TT_CFLAGS) $($1_DEFS) $($1_HARCH) -c $$< -o $$@
$(XLIB_DIR)/$1/tt.elf: $(TT_DEPS) $(call tt_objs,$1,$($1_SCN),$($1_LIST)) $(call xlib,$1)
	$$(call tt_build,$1,$$@,$($1_RAM))
$(XLIB_DIR)/$1/tt-bench.elf: $(TT_DEPS) $(call tt_objs,$1,$(or $($1_TB_SCN),$(TB_SCN)),$(or $($1_TB_LIST),tb_list)) $(call xlib,$1)
	$$(call tt_build,$1,$$@,-DTT_BENCH $(or $($1_BENCH_RAM),$($1_RAM)))
endef
$(foreach t,$(XTARGETS) m3-16k,$(eval $(call tt_target_rules,$t)))

# m0 (and m0-16k, the microbit): one harness per group of scenes; the
# demo in the first only. $1 = group, $2 = target.
define tt_group_rule
$(XLIB_DIR)/$2/tt-$1.elf: $(TT_DEPS) $(call tt_objs,$2,$(call tt_group,$1),tt_list_$1) \
		$(call xlib,$2)
	$$(call tt_build,$2,$$@,$($2_RAM) $(if $(filter 1,$1),,-DTT_NO_DEMO))
endef
$(foreach t,m0 m0-16k,$(foreach g,$(TT_GROUPS),$(eval $(call tt_group_rule,$g,$t))))
tt_elfs = $(if $(filter m0 m0-16k,$1),$(foreach g,$(TT_GROUPS),$(XLIB_DIR)/$1/tt-$g.elf),\
	$(XLIB_DIR)/$1/tt.elf)

# The host reference: the same source, the host core library, one band.
# (Default configuration: equal lines from the 16 KiB builds also show
# that the state snapshot and the cache size do not change the image.)
$(XLIB_DIR)/host/scenes/%.o: $(XLIB_DIR)/scenes/%.c tools/qemu/mr_cscene.h $(wildcard core/*.h)
	@mkdir -p $(@D)
	$(Q)$(HOSTCC) $(HOST_CFLAGS) -Itools/qemu -c $< -o $@
$(XLIB_DIR)/host/tt: $(TT_DEPS) $(call tt_objs,host,$(TT_SCN),tt_list) $(LIB)
	@echo "  TT-LD   $@"
	$(Q)$(HOSTCC) $(HOST_CFLAGS) -DTT_PPM -Iboards/demo -Iboards/qemu -Itools/qemu $(TT_SRC) \
		$(filter %.o,$^) $(LIB) $(HOST_LDFLAGS) $(HOST_LDLIBS) -o $@

# ---------------- test-targets ----------------
# Every target's frame lines against the host's, then the EK-LM3S6965
# OLED captures against the host renderings (qemu-check: only the latter).
# A harness run's time limit: the microbit's heaviest group takes ~30 s
# on a loaded 2-core host (QEMU_TIMEOUT is for the OLED captures).
TT_TIMEOUT ?= 300
TT_RUNS := $(foreach t,$(XTARGETS),$t '$($t_RUN)' '$(abspath $(call tt_elfs,$t))')
LM3S_DIR := $(XLIB_DIR)/lm3s
# The three firmware images, each built by the board rules in its own folder.
lm3s_fw = $(MAKE) --no-print-directory BOARD=ek-lm3s6965 FW_DIR=$(LM3S_DIR)/$1 \
	SCENE=$2 FRAME=0 $(LM3S_DIR)/$1/$3
# SCENE= adds that scene to the EK-LM3S6965 checks (screenshot vs
# mr-render --board ek-lm3s6965 SCENE).
define lm3s_check
	+$(Q)$(call lm3s_fw,demo,,fw-qemu.elf)
	+$(Q)$(call lm3s_fw,oled,tests/targets/scenes/oled.scn,fw-qemu.elf)
	$(if $(SCENE),+$(Q)$(call lm3s_fw,scene,$(SCENE),fw-qemu.elf))
	+$(Q)$(call lm3s_fw,.,,selftest.elf)
	$(Q)QEMU_TIMEOUT=$(QEMU_TIMEOUT) TT_TIMEOUT=$(TT_TIMEOUT) QEMU_ARM='$(QEMU_ARM)' \
		PYTHON='$(PYTHON)' MR_RUN=$(BUILD)/mr-run LM3S_SCENE='$(SCENE)' TT_SCENES='$(TT_SCN)' \
		sh tests/targets/run-targets.sh $(XLIB_DIR) $(XLIB_DIR)/host/tt \
		$(BUILD)/mr-render $1
endef
LM3S_HOST := $(XLIB_DIR)/host/tt $(BUILD)/mr-render $(BUILD)/mr-run $(SCENE2C) $(FW_LIB)
test-targets: $(LM3S_HOST) $(foreach t,$(XTARGETS),$(call tt_elfs,$t))
	$(call lm3s_check,$(TT_RUNS))
qemu-check: $(LM3S_HOST)
	$(call lm3s_check,)

# ---------------- bench-targets ----------------
MRCOUNT := $(XLIB_DIR)/libmrcount.so
$(MRCOUNT): tools/qemu/mrcount.c
	@mkdir -p $(@D)
	@echo "  PLUGIN  $@"
	$(Q)$(HOSTCC) -std=c99 -Wall -Wextra -Werror -O2 -shared -fPIC -fvisibility=hidden $< -o $@

# M0 and M3 with the same configuration and RAM budget: the 16 KiB one
# (microbit) and the default one with room for a single pass.
bench-targets: $(MRCOUNT) $(foreach t,m0-16k m3-16k m0 m3,$(XLIB_DIR)/$t/tt-bench.elf)
	$(Q)QEMU_TIMEOUT=$(QEMU_TIMEOUT) ARM_NM=$(ARM_NM) sh tests/targets/bench.sh $(MRCOUNT) \
		$(foreach t,m0-16k m3-16k m0 m3,$t '$($t_RUN)' $(XLIB_DIR)/$t/tt-bench.elf)

# Where the instructions of one bench case go (tests/targets/mrprof.sh):
#   make bench-profile [PROF_TARGET=m0] [PROF_CASE=0] [PROF_MODE=func|inline|line]
# (case 0: the sphere; inline / line need debug info: CORE_OPT='-O2 -g' in
# its own BUILD folder; Arm targets only)
PROF_TARGET ?= m0
PROF_CASE ?= 0
PROF_MODE ?= func
.PHONY: bench-profile
bench-profile: $(MRCOUNT) $(XLIB_DIR)/$(PROF_TARGET)/tt-bench.elf
	$(Q)QEMU_TIMEOUT=$(QEMU_TIMEOUT) ARM_NM=$(ARM_NM) ARM_ADDR2LINE=$(ARM_PREFIX)addr2line \
		sh tests/targets/mrprof.sh $(MRCOUNT) '$($(PROF_TARGET)_RUN)' \
		$(XLIB_DIR)/$(PROF_TARGET)/tt-bench.elf $(PROF_CASE) $(PROF_MODE)

# make t1-persp-check: mr_persp_rgb_t1 (the Thumb-1 perspective colours,
# core/mr_softdiv.c) against the 64-bit C expression on the Cortex-M0,
# 3.1 M calls (tests/targets/persp_t1.c; about 15 s)
.PHONY: t1-persp-check
t1-persp-check: $(call xlib,m0)
	$(Q)$(m0_XC)gcc $(TT_CFLAGS) $(m0_HARCH) tests/targets/persp_t1.c $(m0_RT) $(m0_LD) \
		$(call xlib,m0) $(m0_LIBS) -o $(XLIB_DIR)/m0/persp_t1.elf
	$(Q)$(m0_RUN) $(XLIB_DIR)/m0/persp_t1.elf

# make t1-setup-check: the Thumb-1 triangle setup helpers (mr_edda_lo_t1,
# mr_edda_hi_t1, mr_plane18_t1, mr_plane20_t1, mr_plane10_t1, mr_pflat_t1;
# core/mr_raster.c) against 64-bit C references on the Cortex-M0, 800,000
# calls (tests/targets/setup_t1.c; a few seconds)
.PHONY: t1-setup-check
t1-setup-check: $(call xlib,m0)
	$(Q)$(m0_XC)gcc $(TT_CFLAGS) $(m0_HARCH) tests/targets/setup_t1.c $(m0_RT) $(m0_LD) \
		$(call xlib,m0) $(m0_LIBS) -o $(XLIB_DIR)/m0/setup_t1.elf
	$(Q)$(m0_RUN) $(XLIB_DIR)/m0/setup_t1.elf

# make t1-clip-check: mr_clip_row1_t1 (a one-term clip row in Thumb-1,
# core/mr_internal.h) against the 64-bit value on the Cortex-M0, 600,000
# calls (tests/targets/clip_t1.c; a few seconds)
.PHONY: t1-clip-check
t1-clip-check: $(call xlib,m0)
	$(Q)$(m0_XC)gcc $(TT_CFLAGS) $(m0_HARCH) tests/targets/clip_t1.c $(m0_RT) $(m0_LD) \
		$(call xlib,m0) $(m0_LIBS) -o $(XLIB_DIR)/m0/clip_t1.elf
	$(Q)$(m0_RUN) $(XLIB_DIR)/m0/clip_t1.elf

# ---------------- size ----------------
$(XLIB_DIR)/%/sizes.o: tests/targets/tt_sizes.c $(wildcard core/*.h) port/mr_port.h
	@mkdir -p $(@D)
	$(Q)$($*_XC)gcc $(CORE_WARN) -ffreestanding -fno-common $($*_ARCH) $($*_DEFS) -Icore -Iport \
		-c $< -o $@

size: $(foreach t,$(XSIZE_TARGETS),$(call xlib,$t) $(XLIB_DIR)/$t/sizes.o) \
		$(FW_DIR)/fw.elf $(XLIB_DIR)/m0-16k/tt-1.elf
	$(Q)sh tests/targets/size.sh $(XLIB_DIR) $(FW_DIR)/fw.elf $(XLIB_DIR)/m0-16k/tt-1.elf \
		$(foreach t,$(XSIZE_TARGETS),$t $($t_XC))

# ---------------- check-noheap ----------------
# Method 1 (notes 5): the library + a minimal app (the demo through the
# band loop) linked with -nostdlib and only -lgcc; method 3: the library's
# undefined symbols. Plus: no float helper and, on the M4F, no FPU
# arithmetic anywhere in the library (FPU register moves are reported).
define noheap_rules
$(XLIB_DIR)/$1/noheap.elf: tests/targets/tt_noheap.c boards/demo/mr_demo.c $($1_RT) \
		$(call xlib,$1) $(TT_DEPS)
	@mkdir -p $$(@D)
	@echo "  LD      $$@"
	$(Q)$($1_XC)gcc $(TT_CFLAGS) $($1_HARCH) tests/targets/tt_noheap.c boards/demo/mr_demo.c \
		$($1_RT) $($1_LD) -Wl,-Map=$$(@:.elf=.map) $(call xlib,$1) -lgcc -o $$@
endef
$(foreach t,$(XSIZE_TARGETS),$(eval $(call noheap_rules,$t)))

check-noheap: $(foreach t,$(XSIZE_TARGETS),$(XLIB_DIR)/$t/noheap.elf) $(FW_DIR)/fw.elf
	$(Q)sh tests/targets/noheap.sh $(XLIB_DIR) $(FW_DIR)/fw.map \
		$(foreach t,$(XSIZE_TARGETS),$t $($t_XC))
