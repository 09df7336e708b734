# Conformance against OpenGL: the OSMesa reference renderer (mr-ref-gl),
# the frame comparison tool (mr-compare) and the link flags of
# tests/test_conform.c, which renders every tests/scenes/*.scn with the core
# and with OSMesa in-process and compares the frames.
# Without OSMesa (libosmesa6-dev) a stub stands in: test_conform then skips.
#   make ref                 mr-ref-gl and mr-compare (no core needed)
HAVE_OSMESA ?= $(if $(wildcard /usr/include/GL/osmesa.h),1,0)
REF_HDR := $(wildcard tests/ref/*.h) $(wildcard sim/*.h) $(wildcard core/*.h)
REF_CFLAGS := $(HOST_CFLAGS) -Itests/ref
ifeq ($(HAVE_OSMESA),1)
REF_GL_OBJ := $(BUILD)/tests/ref/mr_ref_gl.o
REF_GL_LIBS := -lOSMesa
REF_TOOLS := $(BUILD)/mr-ref-gl $(BUILD)/mr-compare
else
REF_GL_OBJ := $(BUILD)/tests/ref/mr_ref_gl_stub.o
REF_GL_LIBS :=
REF_TOOLS := $(BUILD)/mr-compare
endif
REF_CMP_OBJ := $(BUILD)/tests/ref/mr_compare.o
TOOLS += $(REF_TOOLS)

TEST_EXTRA_test_conform := $(REF_GL_OBJ) $(REF_CMP_OBJ)
TEST_LIBS_test_conform := $(REF_GL_LIBS)

.PHONY: ref
ref: $(REF_TOOLS)

$(BUILD)/tests/ref:
	$(Q)mkdir -p $@

$(BUILD)/tests/ref/%.o: tests/ref/%.c $(REF_HDR) | $(BUILD)/tests/ref
	@echo "  HOSTCC  $@"
	$(Q)$(HOSTCC) $(REF_CFLAGS) -c $< -o $@

# mr-ref-gl and mr-compare need the parser and PPM code only, not the core.
$(BUILD)/mr-ref-gl: $(BUILD)/tests/ref/mr-ref-gl.o $(REF_GL_OBJ) $(SIM_LIB)
	@echo "  LINK    $@"
	$(Q)$(HOSTCC) $(HOST_LDFLAGS) $^ $(REF_GL_LIBS) $(HOST_LDLIBS) -o $@

$(BUILD)/mr-compare: $(BUILD)/tests/ref/mr-compare.o $(REF_CMP_OBJ) $(SIM_LIB)
	@echo "  LINK    $@"
	$(Q)$(HOSTCC) $(HOST_LDFLAGS) $^ $(HOST_LDLIBS) -o $@

# make test-persp-tol: the affine fallback of the perspective path
# (MR_PERSP_FLAT_HALF_LSB, core/mr_config.h). The wider setting (2) passes
# the conformance suite against OSMesa, and the frames of the default (1)
# and of 2 are within 1 level per channel of a build without the fallback
# (0) (tests/persp_tol.sh). Each setting is a build of its own under
# $(BUILD)/ptol.
PTOL_DIR := $(BUILD)/ptol
.PHONY: test-persp-tol
test-persp-tol: $(BUILD)/mr-render $(BUILD)/mr-compare
	$(Q)for h in 0 2; do \
		$(MAKE) --no-print-directory BUILD=$(PTOL_DIR)/h$$h \
		MR_DEFS='$(MR_DEFS) -DMR_PERSP_FLAT_HALF_LSB='$$h \
		$(PTOL_DIR)/h$$h/mr-render $(PTOL_DIR)/h$$h/tests/test_conform || exit 1; done
	$(Q)$(PTOL_DIR)/h2/tests/test_conform
	$(Q)sh tests/persp_tol.sh $(BUILD)/mr-compare $(PTOL_DIR)/out $(PTOL_DIR)/h0/mr-render \
		$(BUILD)/mr-render $(PTOL_DIR)/h2/mr-render
