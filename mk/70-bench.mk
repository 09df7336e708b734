# Benchmarks (not part of `make test`: tests never depend on timing).
#   make bench     instructions per frame (callgrind), per pixel and per
#                  triangle, by stage, RAM and SPI time for each scene in
#                  bench/ and the sphere; prints a table and writes
#                  docs/performance.md. Needs valgrind.
BENCH_SPHERE ?= $(firstword $(wildcard bench/sphere1472.scn ../shared/bench/sphere1472.scn))
BENCH_DIR := $(BUILD)/bench
BENCH_TOOLS := $(BUILD)/mr-bench-gen $(BUILD)/mr-bench-px $(BUILD)/mr-bench-info

$(BUILD)/mr-bench-gen: tools/bench/mr_bench_gen.c
	@echo "  HOSTCC  $@"
	$(Q)$(HOSTCC) $(HOST_CFLAGS) $< -lm -o $@
$(BUILD)/mr-bench-px: tools/bench/mr_bench_px.c
	@echo "  HOSTCC  $@"
	$(Q)$(HOSTCC) $(HOST_CFLAGS) $< -o $@
$(BUILD)/mr-bench-info: tools/bench/mr_bench_info.c $(wildcard core/*.h) $(LIB)
	@echo "  HOSTCC  $@"
	$(Q)$(HOSTCC) $(HOST_CFLAGS) $< $(LIB) -o $@

$(BENCH_DIR)/.inputs: $(BUILD)/mr-bench-gen $(wildcard bench/*.scn)
	$(Q)mkdir -p $(BENCH_DIR)
	$(Q)$(BUILD)/mr-bench-gen $(BENCH_DIR)
	$(Q)cp bench/*.scn $(BENCH_DIR)/
	$(Q)touch $@

# The core is measured as boards build it: without the optional
# extensions (EXT_DEFS empty, see mk/05-ext.mk), in its own build folder.
.PHONY: bench-core
ifeq ($(BENCH_INNER),)
bench:
	$(Q)$(MAKE) --no-print-directory BUILD=$(BUILD)/bench-core EXT_DEFS= BENCH_INNER=1 bench-core
else
bench: bench-core
endif
# (plus the sphere and lights with MR_PERSP_FLAT_HALF_LSB=2, a build of its own)
BENCH_TOL_DIR := $(BUILD)/ptol/h2
bench-core: $(BUILD)/mr-render $(BENCH_TOOLS) $(BENCH_DIR)/.inputs
	$(Q)$(MAKE) --no-print-directory BUILD=$(BENCH_TOL_DIR) \
		MR_DEFS='$(MR_DEFS) -DMR_PERSP_FLAT_HALF_LSB=2' $(BENCH_TOL_DIR)/mr-render
	$(Q)BENCH_SPHERE=$(BENCH_SPHERE) BENCH_TOL_RENDER=$(BENCH_TOL_DIR)/mr-render CC=$(CC) \
		sh tools/bench/run_bench.sh $(BUILD) docs/performance.md
