# codegen/implementation.mk: the implementation stages of hinfgen (sampled-data design in
# codegen/sampled, order reduction in codegen/reduce, C emission and golden vectors in
# codegen/emit, the pipeline of stages in codegen/emit/pipeline), the hinfgen and hinfimpl tools,
# `make gen`, and every codegen test suite.
# Reads codegen/codegen.mk's libraries.
#
#   HC_IMPL_LIB   $(BUILD)/lib/libhc_impl.a: the implementation stages
#   $(BIN)/hinfgen  codegen/hinfgen: --spec FILE --out DIR (synthesis, then these stages)
#   DESIGNS       spec basenames under codegen/specs/ that `make gen` builds into
#                 $(BUILD)/gen/<name>/ (the firmware build links every one of them)

IMPL_SRCS := $(sort $(wildcard codegen/sampled/*.cpp codegen/reduce/*.cpp codegen/emit/*.cpp codegen/emit/pipeline/*.cpp))
IMPL_OBJS := $(IMPL_SRCS:%.cpp=$(BUILD)/obj/%.o)
HC_IMPL_LIB := $(BUILD)/lib/libhc_impl.a
$(HC_IMPL_LIB): $(IMPL_OBJS)
	$(call say,AR,$@)
	@mkdir -p $(@D)
	$(Q)rm -f $@ && ar rcs $@ $^
CODEGEN_LIBS := $(HC_IMPL_LIB) $(HC_SYNTH_LIB) $(HC_NUMERICS_LIB)

## DESIGNS   specs (names in codegen/specs/) that `make gen` builds and fw-linux links [the three shipped]
DESIGNS ?= lee_yae_example lee_yae_high_dc impedance_baseline

CPPFLAGS_codegen += -I. -isystem /usr/include/eigen3
CPPFLAGS_tests += -I. -isystem /usr/include/eigen3

# GoogleTest suites: tests/codegen/test_<x>.cpp -> $(BUILD)/tests/codegen/test_<x>, each linked
# with every codegen library (the Makefile's one rule for tests).
CODEGEN_TEST_SRCS := $(sort $(wildcard tests/codegen/test_*.cpp))
$(foreach t,$(CODEGEN_TEST_SRCS),$(eval EXTRA_CXXFLAGS_$(t) := $(CODEGEN_TEST_CPPFLAGS)))
CODEGEN_TESTS := $(CODEGEN_TEST_SRCS:%.cpp=$(BUILD)/%)
# the full-weight tests check the synthesis stage of hinfgen on their designs (before the
# libraries: the link reads $^ in order)
$(BUILD)/tests/codegen/test_weights: $(BUILD)/obj/codegen/hinfgen/synthesis_stage.o
$(CODEGEN_TESTS): $(CODEGEN_LIBS)
# the firmware's and the host simulation's copies of the arm against the robot description
EXTRA_CXXFLAGS_tests/codegen/test_robot_copies.cpp += -Ifirmware/core
$(BUILD)/tests/codegen/test_robot_copies: $(BUILD)/lib/libhc_fwcore.a  # firmware.mk: FWCORE_LIB, included later
TEST_SUITES += $(CODEGEN_TESTS)

# hinfgen: synthesis (codegen/hinfgen/synthesis_stage.cpp) then the implementation stages.
HINFGEN_SRCS := codegen/hinfgen/main.cpp codegen/hinfgen/synthesis_stage.cpp
$(BIN)/hinfgen: $(HINFGEN_SRCS:%.cpp=$(BUILD)/obj/%.o) $(CODEGEN_LIBS)
	$(call say,LD,$@)
	@mkdir -p $(@D)
	$(Q)$(CXX) $(LDFLAGS) $^ -o $@ $(HC_ROBOT_LDLIBS)
ALL_TARGETS += $(BIN)/hinfgen

# End-to-end shell suite of the hinfgen CLI (paper spec, bad spec, assumption violation).
$(BUILD)/tests/codegen/hinfgen_cli: tests/codegen/hinfgen_cli.sh $(BIN)/hinfgen
	@mkdir -p $(@D)
	$(Q)printf '#!/usr/bin/env bash\nexec tests/codegen/hinfgen_cli.sh $(BIN)\n' > $@ && chmod +x $@
TEST_SUITES += $(BUILD)/tests/codegen/hinfgen_cli

# hinfimpl: the implementation stages alone, as a tool (with its own continuous design of the same
# loop for the paper's path). `make gen` runs hinfgen (synthesis, then these stages) for every spec
# in DESIGNS into $(BUILD)/gen/<name>/ (report.{json,md}, compensator.{h,c}, golden,
# sampled_dc.toml, plots).
$(BIN)/hinfimpl: $(BUILD)/obj/codegen/emit/cli/hinfimpl.o $(CODEGEN_LIBS)
	$(call say,LD,$@)
	@mkdir -p $(@D)
	$(Q)$(CXX) $(LDFLAGS) $^ -o $@ $(HC_ROBOT_LDLIBS)
ALL_TARGETS += $(BIN)/hinfimpl

## make gen       hinfgen on every spec of DESIGNS (and SPEC) into $(BUILD)/gen/<name>/
# make gen: every spec in DESIGNS, and SPEC when it is another one (into $(BUILD)/gen/<name>/,
# the name from the spec).
IMPL_GEN_OUT := $(DESIGNS:%=$(BUILD)/gen/%/compensator.c)
$(BUILD)/gen/%/compensator.c $(BUILD)/gen/%/compensator.h $(BUILD)/gen/%/compensator_golden.c \
  $(BUILD)/gen/%/compensator_golden.h: codegen/specs/%.toml $(wildcard codegen/robots/*.urdf) $(BIN)/hinfgen
	$(call say,HINFGEN,$(BUILD)/gen/$*)
	@mkdir -p $(BUILD)/gen/$*
	$(Q)$(BIN)/hinfgen --spec $< --out $(BUILD)/gen/$*
gen: $(IMPL_GEN_OUT)
	$(Q)$(if $(filter $(SPEC),$(DESIGNS:%=codegen/specs/%.toml)),true,$(BIN)/hinfgen --spec $(SPEC) --out-root $(BUILD)/gen)

# Precompiled headers (the top-level Makefile's use_pch): codegen/lib/precompiled.hpp (Eigen and
# the common standard headers) for every codegen source, tests/codegen/precompiled.hpp (that and
# GoogleTest) for the suites; the header of the suites gets their flags.
CODEGEN_SRCS := $(HC_NUMERICS_SRCS) $(HC_SYNTH_SRCS) $(IMPL_SRCS) $(HINFGEN_SRCS) codegen/emit/cli/hinfimpl.cpp
$(eval $(call use_pch,codegen/lib/precompiled.hpp,$(CODEGEN_SRCS)))
EXTRA_CXXFLAGS_tests/codegen/precompiled.hpp := $(CODEGEN_TEST_CPPFLAGS)
$(eval $(call use_pch,tests/codegen/precompiled.hpp,$(CODEGEN_TEST_SRCS)))
