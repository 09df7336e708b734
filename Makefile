# microraster - plain Makefile.
#   make                 host library and tools into $(BUILD)/
#   make demo            render the built-in demo to build/demo.ppm
#   make test            every test; ends with "N passed, N failed"
#   make CROSS_COMPILE=arm-none-eabi- TARGET_CFLAGS='-mcpu=cortex-m0plus -mthumb' lib
#   V=1 for verbose commands, BUILD=dir for another output folder,
#   SAN=1 for ASan+UBSan host builds.
# Each part of the tree adds its rules in mk/<part>.mk.

BUILD ?= build
CROSS_COMPILE ?=
ifneq ($(CROSS_COMPILE),)
CC := $(CROSS_COMPILE)gcc
AR := $(CROSS_COMPILE)ar
endif
HOSTCC ?= cc
ifeq ($(V),1)
Q :=
else
Q := @
endif

# The core: C99, freestanding, no float, warnings are errors.
CORE_WARN := -std=c99 -Wall -Wextra -Werror -Wshadow -Wstrict-prototypes \
	-Wmissing-prototypes -Wpointer-arith -Wundef -Wdouble-promotion \
	-Wcast-qual -Wvla -Wwrite-strings -pedantic
CORE_OPT ?= -O2
CORE_CFLAGS := $(CORE_WARN) $(CORE_OPT) -ffreestanding -fno-common \
	-ffunction-sections -fdata-sections -Icore $(TARGET_CFLAGS) $(MR_DEFS)

# Host programs (sim, tests, port): C99 plus POSIX.
HOST_WARN := -std=c99 -Wall -Wextra -Werror -Wshadow -Wno-unused-function
HOST_CFLAGS := $(HOST_WARN) -O2 -g -D_DEFAULT_SOURCE -D_POSIX_C_SOURCE=200809L \
	-Icore -Isim -Iport $(MR_DEFS)
HOST_LDLIBS := -lm
ifeq ($(SAN),1)
SAN_FLAGS := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
HOST_CFLAGS += $(SAN_FLAGS)
CORE_HOST_EXTRA := $(SAN_FLAGS)
HOST_LDFLAGS += $(SAN_FLAGS)
endif

CORE_SRC := $(wildcard core/*.c)
CORE_OBJ := $(CORE_SRC:%.c=$(BUILD)/%.o)
LIB := $(BUILD)/libmicroraster.a

TOOLS :=
TEST_BINS :=

.PHONY: all lib tools demo test goldens bench size clean
ifneq ($(CROSS_COMPILE),)
all: lib
else
all: lib tools
endif

lib: $(LIB)

$(BUILD)/core/%.o: core/%.c $(wildcard core/*.h) | $(BUILD)/core
	@echo "  CC      $@"
	$(Q)$(CC) $(CORE_CFLAGS) $(CORE_HOST_EXTRA) -c $< -o $@

$(LIB): $(CORE_OBJ)
	@echo "  AR      $@"
	$(Q)rm -f $@ && $(AR) rcs $@ $^

$(BUILD)/core:
	$(Q)mkdir -p $@

-include $(sort $(wildcard mk/*.mk))

tools: $(TOOLS)

test: $(TEST_BINS)
	$(Q)sh tests/run.sh $(TEST_BINS)

clean:
	rm -rf $(BUILD)
