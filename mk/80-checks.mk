# The core links no heap, stdio or float helpers: checked on the host
# objects and on cross builds for Cortex-M0+ and RV32IMAC.
CHECK_M0 := $(BUILD)/check-m0plus
CHECK_RV := $(BUILD)/check-rv32
$(CHECK_M0)/.done: $(CORE_SRC) $(wildcard core/*.h)
	$(Q)if command -v arm-none-eabi-gcc >/dev/null; then \
		$(MAKE) --no-print-directory BUILD=$(CHECK_M0) CROSS_COMPILE=arm-none-eabi- \
		TARGET_CFLAGS='-mcpu=cortex-m0plus -mthumb' CORE_OPT=-Os lib >/dev/null; fi
	$(Q)mkdir -p $(CHECK_M0) && touch $@
$(CHECK_RV)/.done: $(CORE_SRC) $(wildcard core/*.h)
	$(Q)if command -v riscv64-unknown-elf-gcc >/dev/null; then \
		$(MAKE) --no-print-directory BUILD=$(CHECK_RV) CROSS_COMPILE=riscv64-unknown-elf- \
		TARGET_CFLAGS='-march=rv32imac -mabi=ilp32' CORE_OPT=-Os lib >/dev/null; fi
	$(Q)mkdir -p $(CHECK_RV) && touch $@
$(BUILD)/tests/check_core_symbols: tests/check_core_symbols.sh $(LIB) $(CHECK_M0)/.done $(CHECK_RV)/.done | $(BUILD)/tests
	$(Q)printf '#!/bin/sh\nexec sh %s %s nm %s arm-none-eabi-nm %s riscv64-unknown-elf-nm\n' \
		"$(CURDIR)/tests/check_core_symbols.sh" "$(CURDIR)/$(BUILD)/core" \
		"$(CURDIR)/$(CHECK_M0)/core" "$(CURDIR)/$(CHECK_RV)/core" > $@ && chmod +x $@
TEST_BINS += $(BUILD)/tests/check_core_symbols

# The core under the project's warnings (CORE_WARN, nothing suppressed) at
# -O0 .. -O3, -Os, -Og on Cortex-M0+/M3/M4F, RV32 and the host, and in the
# targets' configurations (tests/check_flags.sh has the matrix): a board
# that compiles core/*.c into its firmware with -Wall -Wextra -Werror
# builds at any optimization level.
.PHONY: check-flags
check-flags:
	$(Q)sh tests/check_flags.sh '$(CORE_WARN)' 2
