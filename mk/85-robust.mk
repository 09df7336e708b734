# Robustness (fuzz/, tests/test_hostile.c, tools/robust/): sanitized tests,
# valgrind, libFuzzer harnesses and their replay, static analysis.
#   make test-san            make test with ASan+UBSan in build-san/
#   make test-valgrind       parser tests and mr-render on tests/scenes under valgrind
#   make fuzz FUZZ_SECONDS=N each libFuzzer harness for N s (default 60)
#   make lint                cppcheck + clang-tidy on core/ and port/
#   make test-display-faults mr-run on the fake kernel with injected display faults
#                            (alias test-faults; also part of make test)
#   make test                also replays fuzz/regress/ and fuzz/corpus/ (replay_fuzz_*)

# Cross builds (the 80-checks sub-makes inherit SAN=1 from the command line)
# never get the host sanitizers.
ifneq ($(CROSS_COMPILE),)
CORE_HOST_EXTRA :=
endif

FUZZ_HARNESSES := fuzz_scene fuzz_obj fuzz_core
FUZZ_BUILD ?= build-fuzz
FUZZ_CC ?= clang
FUZZ_SECONDS ?= 60
# libFuzzer options for `make fuzz` (-jobs, -dict, ...); crashes land in
# $(FUZZ_BUILD)/artifacts/<harness>/, new inputs in $(FUZZ_BUILD)/corpus/.
FUZZ_OPTS ?= -max_len=8192 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
FUZZ_SAN := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
# FUZZ_RECOVER=1 (with its own FUZZ_BUILD): UBSan reports and goes on, for
# surveying every UB site in one run (ASan errors still stop the run).
ifeq ($(FUZZ_RECOVER),1)
FUZZ_SAN := -fsanitize=address,undefined -fsanitize-recover=undefined -fno-omit-frame-pointer
endif
# Harness options shared by both builds: OBJ directory of fuzz_scene, the
# 2D overlay when the core has it.
FUZZ_DEFS := -DFUZZ_OBJ_DIR='"$(CURDIR)/fuzz/obj"' \
	$(if $(wildcard core/mr_draw2d.c),-DMR_FUZZ_DRAW2D=1)
FUZZ_CORE_CFLAGS := $(filter-out -Werror,$(CORE_WARN)) -O1 -g -ffreestanding -fno-common \
	-Icore $(MR_DEFS) $(FUZZ_SAN) -fsanitize=fuzzer-no-link
FUZZ_HOST_CFLAGS := $(filter-out -Werror,$(HOST_WARN)) -O1 -g -D_DEFAULT_SOURCE \
	-D_POSIX_C_SOURCE=200809L -Icore -Isim -Iport -Ifuzz $(MR_DEFS) $(FUZZ_SAN) \
	-fsanitize=fuzzer-no-link $(FUZZ_DEFS)
FUZZ_CORE_OBJ := $(CORE_SRC:%.c=$(FUZZ_BUILD)/%.o)
FUZZ_SIM_OBJ := $(SIM_SRC:%.c=$(FUZZ_BUILD)/%.o)
FUZZ_BINS := $(FUZZ_HARNESSES:%=$(FUZZ_BUILD)/%)
FUZZ_HDR := $(wildcard core/*.h sim/*.h fuzz/*.h)

.PHONY: fuzz fuzz-build test-san test-valgrind lint
fuzz-build: $(FUZZ_BINS)

$(FUZZ_BUILD)/core/%.o: core/%.c $(FUZZ_HDR)
	@mkdir -p $(@D)
	@echo "  FUZZCC  $@"
	$(Q)$(FUZZ_CC) $(FUZZ_CORE_CFLAGS) -c $< -o $@
$(FUZZ_BUILD)/sim/%.o: sim/%.c $(FUZZ_HDR)
	@mkdir -p $(@D)
	@echo "  FUZZCC  $@"
	$(Q)$(FUZZ_CC) $(FUZZ_HOST_CFLAGS) -c $< -o $@
$(FUZZ_BUILD)/fuzz/%.o: fuzz/%.c $(FUZZ_HDR)
	@mkdir -p $(@D)
	@echo "  FUZZCC  $@"
	$(Q)$(FUZZ_CC) $(FUZZ_HOST_CFLAGS) -c $< -o $@
$(FUZZ_BUILD)/fuzz_%: $(FUZZ_BUILD)/fuzz/fuzz_%.o $(FUZZ_SIM_OBJ) $(FUZZ_CORE_OBJ)
	@echo "  FUZZLD  $@"
	$(Q)$(FUZZ_CC) $(FUZZ_SAN) -fsanitize=fuzzer $^ -lm -o $@

# Each harness for FUZZ_SECONDS on a scratch copy of its seed corpus (the
# committed fuzz/corpus/ is not modified); the run stops at the first crash.
# One target per harness (fuzz-run-<harness>), so `make -jN fuzz` runs N
# harnesses at once; each prints its summary when it ends.
FUZZ_RUNS := $(FUZZ_HARNESSES:%=fuzz-run-%)
.PHONY: $(FUZZ_RUNS)
fuzz: $(FUZZ_RUNS)
$(FUZZ_RUNS): fuzz-run-%: $(FUZZ_BUILD)/%
	$(Q)h=$*; mkdir -p $(FUZZ_BUILD)/corpus/$$h $(FUZZ_BUILD)/artifacts/$$h; rc=0; \
	$(FUZZ_BUILD)/$$h $(FUZZ_OPTS) -max_total_time=$(FUZZ_SECONDS) \
		$$(test -f fuzz/$$h.dict && echo -dict=fuzz/$$h.dict) \
		-artifact_prefix=$(CURDIR)/$(FUZZ_BUILD)/artifacts/$$h/ \
		$(FUZZ_BUILD)/corpus/$$h fuzz/corpus/$$h \
		$$(test -d fuzz/regress/$$h && echo fuzz/regress/$$h) \
		> $(FUZZ_BUILD)/$$h.log 2>&1 || rc=$$?; \
	out=$$({ echo "== fuzz $$h for $(FUZZ_SECONDS) s"; \
	grep -E '^(stat::|#[0-9]+ *DONE|==[0-9]+==ERROR|SUMMARY|.*fuzz check failed)' \
		$(FUZZ_BUILD)/$$h.log | head -n 20; \
	if [ $$rc -ne 0 ]; then tail -n 40 $(FUZZ_BUILD)/$$h.log; \
		echo "fuzz $$h: FAILED (status $$rc), inputs in $(FUZZ_BUILD)/artifacts/$$h/"; fi; }); \
	printf '%s\n' "$$out"; exit $$rc

# The replay of fuzz/regress/<harness>/ and fuzz/corpus/<harness>/ in
# `make test`: fuzz/replay.c + the harness, built like the other tests
# (gcc, or ASan+UBSan with SAN=1), no libFuzzer.
REPLAY_BINS := $(FUZZ_HARNESSES:%=$(BUILD)/tests/replay_%)
TEST_BINS += $(REPLAY_BINS)
$(BUILD)/fuzz:
	$(Q)mkdir -p $@
$(BUILD)/fuzz/%.o: fuzz/%.c $(FUZZ_HDR) | $(BUILD)/fuzz
	@echo "  HOSTCC  $@"
	$(Q)$(HOSTCC) $(HOST_CFLAGS) -Ifuzz $(FUZZ_DEFS) -c $< -o $@
$(BUILD)/tests/replay_%: fuzz/replay.c $(BUILD)/fuzz/%.o $(SIM_LIB) $(LIB) $(FUZZ_HDR) | $(BUILD)/tests
	@echo "  TEST-CC $@"
	$(Q)$(HOSTCC) $(HOST_CFLAGS) -Ifuzz -DREPLAY_NAME='"replay_$*"' \
		-DREPLAY_DIRS='"$(CURDIR)/fuzz/regress/$*:$(CURDIR)/fuzz/corpus/$*"' \
		fuzz/replay.c $(BUILD)/fuzz/$*.o $(SIM_LIB) $(LIB) $(HOST_LDFLAGS) $(HOST_LDLIBS) -o $@
.SECONDARY: $(FUZZ_CORE_OBJ) $(FUZZ_SIM_OBJ) $(FUZZ_HARNESSES:%=$(FUZZ_BUILD)/fuzz/%.o) \
	$(FUZZ_HARNESSES:%=$(BUILD)/fuzz/%.o)

# ---- static analysis: cppcheck + clang-tidy (.clang-tidy) on core/ and port/
# The port files are the ones the build compiles (port/mr_gpio_gpiod1.c or
# 2.c as pkg-config says), each with the flags of its build.
CPPCHECK ?= cppcheck
CLANG_TIDY ?= clang-tidy
# clang-tidy runs one file per job (about 30 s for the largest)
LINT_JOBS ?= $(shell nproc 2>/dev/null || echo 2)
LINT_CORE_SRC = $(CORE_SRC) $(PORT_PANEL_SRC)
LINT_HOST_SRC = $(PORT_HOST_SRC) $(PORT_LINUX_SRC) $(wildcard port/mr_run.c)
LINT_CORE_FLAGS = -std=c99 -ffreestanding -Icore -Iport $(MR_DEFS)
LINT_HOST_FLAGS = -std=c99 -D_DEFAULT_SOURCE -D_POSIX_C_SOURCE=200809L -Icore -Isim -Iport \
	-Iboards/linux -Iboards/demo $(GPIOD_CFLAGS) $(MR_DEFS)
CPPCHECK_FLAGS := --std=c99 --enable=warning,portability,performance --inline-suppr \
	--error-exitcode=1 --quiet --suppress=missingIncludeSystem \
	--suppress=unusedStructMember --suppressions-list=tools/robust/cppcheck.supp \
	-D__GNUC__ -D__x86_64__

lint:
	$(Q)fail=0; echo "== cppcheck core/ port/"; \
	$(CPPCHECK) $(CPPCHECK_FLAGS) -Icore -Iport $(LINT_CORE_SRC) || fail=1; \
	$(CPPCHECK) $(CPPCHECK_FLAGS) -Icore -Iport -Isim -Iboards/linux -Iboards/demo \
		-D_DEFAULT_SOURCE $(LINT_HOST_SRC) || fail=1; \
	echo "== clang-tidy core/ port/"; \
	printf '%s\n' $(LINT_CORE_SRC) | xargs -P $(LINT_JOBS) -I{} \
		sh -c '$(CLANG_TIDY) --quiet {} -- $(LINT_CORE_FLAGS) 2>/dev/null' || fail=1; \
	printf '%s\n' $(LINT_HOST_SRC) | xargs -P $(LINT_JOBS) -I{} \
		sh -c '$(CLANG_TIDY) --quiet {} -- $(LINT_HOST_FLAGS) 2>/dev/null' || fail=1; \
	if [ $$fail -ne 0 ]; then echo "lint: findings above"; exit 1; fi; echo "lint: clean"

# ---- sanitizers and valgrind -------------------------------------------
SAN_BUILD ?= build-san
VG_BUILD ?= build-vg
# verify_asan_link_order=0: test_port_linux and display_faults preload the
# fake kernel before the ASan runtime (test_port_linux only adds it to an
# unset ASAN_OPTIONS).
SAN_ENV := ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1:verify_asan_link_order=0 \
	UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	LSAN_OPTIONS=suppressions=$(CURDIR)/tools/robust/lsan.supp:print_suppressions=0
test-san:
	$(Q)$(SAN_ENV) $(MAKE) --no-print-directory test SAN=1 BUILD=$(SAN_BUILD)

# valgrind on the parser tests, the fuzz replays (scene and OBJ: the
# parsers) and mr-render on every tests/scenes/*.scn in one band and in
# 7-row bands with a 4096-primitive bin (several geometry passes). Built without
# sanitizers in $(VG_BUILD).
VALGRIND := valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite \
	--suppressions=$(CURDIR)/tools/robust/valgrind.supp
VG_TESTS = $(if $(wildcard tests/test_scene.c),$(VG_BUILD)/tests/test_scene) \
	$(VG_BUILD)/tests/replay_fuzz_scene $(VG_BUILD)/tests/replay_fuzz_obj
test-valgrind:
	$(Q)$(MAKE) --no-print-directory BUILD=$(VG_BUILD) $(VG_BUILD)/mr-render $(VG_TESTS)
	$(Q)fail=0; for t in $(VG_TESTS); do echo "== valgrind $$t"; \
		$(VALGRIND) --trace-children=yes $$t > $(VG_BUILD)/vg.log 2>&1 || \
			{ fail=1; cat $(VG_BUILD)/vg.log; }; tail -n 1 $(VG_BUILD)/vg.log; done; \
	mkdir -p $(VG_BUILD)/vg-out; \
	for s in tests/scenes/*.scn; do n=$$(basename $$s .scn); \
		for opt in "" "--band 7 --bin 4096 --format rgb565"; do \
		$(VALGRIND) $(VG_BUILD)/mr-render $$s -o $(VG_BUILD)/vg-out/$$n.ppm $$opt \
			> $(VG_BUILD)/vg.log 2>&1 || { fail=1; echo "FAIL valgrind mr-render $$s $$opt"; \
			cat $(VG_BUILD)/vg.log; }; done; done; \
	if [ $$fail -ne 0 ]; then echo "test-valgrind: FAILED"; exit 1; fi; \
	echo "test-valgrind: clean"

# ---- display faults: mr-run on the fake kernel with injected faults ------
$(BUILD)/faultshim.so: tools/robust/faultshim.c tests/fakekernel/mrfake.h
	@echo "  SO      $@"
	$(Q)$(HOSTCC) -std=gnu99 -Wall -Wextra -Werror -O2 -g -fPIC -shared -Itests/fakekernel \
		$< -o $@ -ldl
# (ASan builds: the fake is preloaded before the ASan runtime, as in
# test_port_linux, hence verify_asan_link_order=0.)
.PHONY: test-display-faults test-faults
test-display-faults: $(BUILD)/mr-run $(FAKEKERNEL_SO) $(BUILD)/faultshim.so
	$(Q)ASAN_OPTIONS=$${ASAN_OPTIONS:+$$ASAN_OPTIONS:}verify_asan_link_order=0 \
		sh tools/robust/display-faults.sh $(BUILD)
test-faults: test-display-faults

# ... and in `make test` (where mr-run is built: libgpiod found), as the
# test program $(BUILD)/tests/display_faults (a two-line script).
ifneq ($(GPIOD_PKG),)
DISPLAY_FAULTS_TEST := $(BUILD)/tests/display_faults
TEST_BINS += $(DISPLAY_FAULTS_TEST)
$(DISPLAY_FAULTS_TEST): tools/robust/display-faults.sh $(BUILD)/mr-run $(FAKEKERNEL_SO) \
		$(BUILD)/faultshim.so | $(BUILD)/tests
	@echo "  SCRIPT  $@"
	$(Q)printf '#!/bin/sh\nASAN_OPTIONS=$${ASAN_OPTIONS:+$$ASAN_OPTIONS:}verify_asan_link_order=0 exec sh %s %s\n' \
		"$(CURDIR)/tools/robust/display-faults.sh" "$(abspath $(BUILD))" > $@ && chmod +x $@
endif
