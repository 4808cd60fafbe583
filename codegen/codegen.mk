# codegen/codegen.mk: the design tool chain's host side (issue 3: synthesis; issue 4, branch emit:
# sampled-data design, reduction, C emission). C++17 + Eigen; no Python anywhere.
#
#   $(BUILD)/lib/libhc_numerics.a  codegen/lib: StateSpace operations, Schur/Lyapunov/Riccati,
#                                   frequency response and norms
#   $(BUILD)/lib/libhc_synth.a     codegen/synth: H-infinity standard problem, spec parser,
#                                   model-matching plant of the paper (eqs 10-12, 19-23)
#   $(BIN)/hinfgen                 codegen/hinfgen: --spec FILE --out DIR
#   make gen                       runs hinfgen on $(SPEC) into $(BUILD)/gen/<name>/

CPPFLAGS_codegen := -g0 -isystem /usr/include/eigen3 -Icodegen/lib -Icodegen/synth -Icodegen
CODEGEN_TEST_CPPFLAGS := -g0 -isystem /usr/include/eigen3 -Icodegen/lib -Icodegen/synth -Icodegen

HC_NUMERICS_SRCS := codegen/lib/linalg.cpp codegen/lib/ss_ops.cpp codegen/lib/norms.cpp
HC_NUMERICS_LIB  := $(BUILD)/lib/libhc_numerics.a
HC_SYNTH_SRCS    := $(wildcard codegen/synth/*.cpp)
HC_SYNTH_LIB     := $(BUILD)/lib/libhc_synth.a

$(HC_NUMERICS_LIB): $(HC_NUMERICS_SRCS:%.cpp=$(BUILD)/obj/%.o)
	$(call say,AR,$@)
	@mkdir -p $(@D)
	$(Q)rm -f $@ && ar rcs $@ $^

$(HC_SYNTH_LIB): $(HC_SYNTH_SRCS:%.cpp=$(BUILD)/obj/%.o)
	$(call say,AR,$@)
	@mkdir -p $(@D)
	$(Q)rm -f $@ && ar rcs $@ $^

ALL_TARGETS += $(HC_NUMERICS_LIB)

# GoogleTest suites for codegen/lib and codegen/synth: tests/codegen/test_<x>.cpp -> $(BIN)/tests/codegen_<x>
CODEGEN_TESTS := $(filter-out tests/codegen/emit% tests/codegen/sampled% tests/codegen/reduce%, \
                   $(wildcard tests/codegen/test_*.cpp))
$(foreach t,$(CODEGEN_TESTS),$(eval EXTRA_CXXFLAGS_$(t) := $(CODEGEN_TEST_CPPFLAGS)))
CODEGEN_TEST_BINS := $(patsubst tests/codegen/test_%.cpp,$(BIN)/tests/codegen_%,$(CODEGEN_TESTS))

$(BIN)/tests/codegen_%: $(BUILD)/obj/tests/codegen/test_%.o $(HC_SYNTH_LIB) $(HC_NUMERICS_LIB)
	$(call say,LD,$@)
	@mkdir -p $(@D)
	$(Q)$(CXX) $(LDFLAGS) $^ -o $@ -lgtest -lgtest_main -pthread

TEST_SUITES += $(CODEGEN_TEST_BINS)

# Keep test objects (they are intermediate in the pattern chain and make would delete them).
.SECONDARY: $(patsubst %.cpp,$(BUILD)/obj/%.o,$(CODEGEN_TESTS))

# End-to-end shell suite of the hinfgen CLI (paper spec, bad spec, assumption violation).
$(BUILD)/tests/codegen_hinfgen_cli: tests/codegen/hinfgen_cli.sh $(BIN)/hinfgen
	@mkdir -p $(@D)
	$(Q)printf '#!/usr/bin/env bash\nexec tests/codegen/hinfgen_cli.sh $(BIN)\n' > $@ && chmod +x $@
TEST_SUITES += $(BUILD)/tests/codegen_hinfgen_cli
