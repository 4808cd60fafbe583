# codegen/codegen.mk: the design tool chain's host side. C++17 + Eigen; no Python anywhere.
# codegen/implementation.mk (read after this file) adds the implementation stages and hinfgen.
#
#   $(BUILD)/lib/libhc_numerics.a  codegen/lib: StateSpace operations, Schur/Lyapunov/Riccati,
#                                   frequency response and norms
#   $(BUILD)/lib/libhc_synth.a     codegen/synth: H-infinity standard problem, spec parser,
#                                   model-matching plant of the paper (eqs 10-12, 19-23)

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

# The GoogleTest suites (tests/codegen/test_*.cpp) and hinfgen's CLI suite are in
# codegen/implementation.mk: they link the implementation stages too.
