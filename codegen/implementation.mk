# codegen/implementation.mk: the implementation stages of hinfgen (issue 4): sampled-data
# design (codegen/sampled), order reduction (codegen/reduce), C emission and golden vectors
# (codegen/emit), and their tests (tests/codegen/{sampled,reduce,emit}*).
#
# HINFGEN_EXTRA_OBJS  objects hinfgen links for these stages (codegen.mk adds them to hinfgen)
# DESIGNS             spec basenames under codegen/specs/ that `make gen` builds into
#                     $(BUILD)/gen/<name>/ (the firmware build links every one of them)

IMPL_SRCS := $(sort $(wildcard codegen/sampled/*.cpp codegen/reduce/*.cpp codegen/emit/*.cpp))
IMPL_OBJS := $(IMPL_SRCS:%.cpp=$(BUILD)/obj/%.o)
HINFGEN_EXTRA_OBJS += $(IMPL_OBJS)

DESIGNS ?= lee_yae_example lee_yae_high_dc impedance_baseline

CPPFLAGS_codegen += -I. -isystem /usr/include/eigen3
CPPFLAGS_tests += -I. -isystem /usr/include/eigen3

# One GoogleTest suite per stage.
IMPL_TEST_NAMES := sampled reduce emit
define impl_test
IMPL_TEST_SRCS_$(1) := $$(filter-out tests/codegen/emit_pipeline_test.cpp,$$(sort $$(wildcard tests/codegen/$(1)*_test.cpp)))
$$(BIN)/test_codegen_$(1): $$(IMPL_TEST_SRCS_$(1):%.cpp=$$(BUILD)/obj/%.o) $$(IMPL_OBJS) $$(HC_SYNTH_LIB) $$(HC_NUMERICS_LIB)
	$$(call say,LD,$$@)
	@mkdir -p $$(@D)
	$$(Q)$$(CXX) $$(LDFLAGS) $$^ -o $$@ -lgtest -lgtest_main -pthread
TEST_SUITES += $$(if $$(IMPL_TEST_SRCS_$(1)),$$(BIN)/test_codegen_$(1))
endef
$(foreach t,$(IMPL_TEST_NAMES),$(eval $(call impl_test,$(t))))

# End-to-end suite: the implementation stages with the synthesis library (codegen/synth).
$(BIN)/test_codegen_emit_pipeline: $(BUILD)/obj/tests/codegen/emit_pipeline_test.o $(IMPL_OBJS) $(HC_SYNTH_LIB) $(HC_NUMERICS_LIB)
	$(call say,LD,$@)
	@mkdir -p $(@D)
	$(Q)$(CXX) $(LDFLAGS) $^ -o $@ -lgtest -lgtest_main -pthread
TEST_SUITES += $(BIN)/test_codegen_emit_pipeline

# hinfimpl: the implementation stages alone, as a tool (with its own continuous design of the same
# loop for the paper's path). `make gen` runs hinfgen (synthesis, then these stages) for every spec
# in DESIGNS into $(BUILD)/gen/<name>/ (report.{json,md}, compensator.{h,c}, golden,
# sampled_dc.toml, plots).
$(BIN)/hinfimpl: $(BUILD)/obj/codegen/emit/cli/hinfimpl.o $(IMPL_OBJS) $(HC_SYNTH_LIB) $(HC_NUMERICS_LIB)
	$(call say,LD,$@)
	@mkdir -p $(@D)
	$(Q)$(CXX) $(LDFLAGS) $^ -o $@
ALL_TARGETS += $(BIN)/hinfimpl

IMPL_GEN_SPECS := $(wildcard $(DESIGNS:%=codegen/specs/%.toml))
IMPL_GEN_OUT := $(IMPL_GEN_SPECS:codegen/specs/%.toml=$(BUILD)/gen/%/compensator.c)
$(BUILD)/gen/%/compensator.c: codegen/specs/%.toml $(BIN)/hinfgen
	$(call say,HINFGEN,$(@D))
	@mkdir -p $(@D)
	$(Q)$(BIN)/hinfgen --spec $< --out $(@D)
.PHONY: impl-gen
impl-gen: $(IMPL_GEN_OUT)
gen: impl-gen
