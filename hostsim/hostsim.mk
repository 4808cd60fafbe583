# hostsim/hostsim.mk: the ODE plant (hostsim/sim), its CAN side (hostsim/io), the hostsim,
# hiltable and hilsim binaries and the HIL run. Reads hostsim/telemetry.mk (the LCM publisher)
# and firmware/firmware.mk (the core and designs hilsim links).

HOSTSIM_ODE_CFLAGS := $(shell pkg-config --cflags ode) -DdDOUBLE
HOSTSIM_ODE_LIBS   := $(shell pkg-config --libs ode)
# toml++ header-only, never the shared library: codegen/lib/toml_checked.hpp turns the parser's
# internal checks into exceptions, which the packaged library (NDEBUG) compiles as assumptions.
HOSTSIM_TOML_CFLAGS := -DTOML_HEADER_ONLY=1
HOSTSIM_TOML_LIBS   :=
CPPFLAGS_hostsim   += -Ihostsim/sim -Ican/tools $(HOSTSIM_ODE_CFLAGS) $(HOSTSIM_TOML_CFLAGS)

HOSTSIM_SIM_SRC := $(wildcard hostsim/sim/*.cpp)
HOSTSIM_SIM_OBJ := $(HOSTSIM_SIM_SRC:%.cpp=$(BUILD)/obj/%.o)
HOSTSIM_LIB     := $(BUILD)/lib/libhc_hostsim.a

$(HOSTSIM_LIB): $(HOSTSIM_SIM_OBJ)
	$(call say,AR,$@)
	@mkdir -p $(@D)
	$(Q)rm -f $@ && ar rcs $@ $^

# Unit tests (GoogleTest), tests/hostsim/test_*.cpp (the Makefile's one rule for tests); those
# over frames (test_can_*) link hostsim/io and the CAN libraries too.
HOSTSIM_TEST_SRC := $(wildcard tests/hostsim/test_*.cpp)
HOSTSIM_TESTS    := $(HOSTSIM_TEST_SRC:%.cpp=$(BUILD)/%)
$(foreach f,$(HOSTSIM_TEST_SRC),$(eval EXTRA_CXXFLAGS_$(f) := -Ihostsim/sim $(HOSTSIM_ODE_CFLAGS) $(HOSTSIM_TOML_CFLAGS)))
TEST_LDLIBS_hostsim := $(HOSTSIM_ODE_LIBS) $(HOSTSIM_TOML_LIBS)
ALL_TARGETS += $(HOSTSIM_LIB)
TEST_SUITES += $(HOSTSIM_TESTS)

# --- CAN side: hostsim/io ---------------------------------------------------------------------
HOSTSIM_IO_SRC := $(wildcard hostsim/io/*.cpp)
HOSTSIM_IO_OBJ := $(HOSTSIM_IO_SRC:%.cpp=$(BUILD)/obj/%.o)
HOSTSIM_IO_LIB := $(BUILD)/lib/libhc_hostsim_io.a
HOSTSIM_CAN_LIBS := $(HOSTSIM_IO_LIB) $(CANLINUX_LIB) $(CANPROTO_LIB)
$(foreach f,$(HOSTSIM_IO_SRC),$(eval EXTRA_CXXFLAGS_$(f) := -Ihostsim/io $(CANLINUX_INC)))
$(foreach f,$(wildcard tests/hostsim/test_can_*.cpp),$(eval EXTRA_CXXFLAGS_$(f) += -Ihostsim/io $(CANLINUX_INC)))

$(HOSTSIM_IO_LIB): $(HOSTSIM_IO_OBJ)
	$(call say,AR,$@)
	@mkdir -p $(@D)
	$(Q)rm -f $@ && ar rcs $@ $^

$(filter $(BUILD)/tests/hostsim/test_can_%,$(HOSTSIM_TESTS)): $(HOSTSIM_CAN_LIBS)
$(HOSTSIM_TESTS): $(HOSTSIM_LIB)

# hostsim: the plant against a real CAN interface; every bus frame goes through hc_bridge (the
# decoder of can2lcm, hostsim/telemetry.mk) onto LCM.
EXTRA_CXXFLAGS_hostsim/main.cpp := -Ihostsim/io $(CANLINUX_INC) $(TELEM_INC) -DHOSTSIM_WITH_LCM=1
$(BUILD)/obj/hostsim/main.o: | $(TELEM_GEN_H)
$(BIN)/hostsim: $(BUILD)/obj/hostsim/main.o $(HOSTSIM_CAN_LIBS) $(HOSTSIM_LIB) $(TELEM_BRIDGE_LIB) $(TELEM_LIB)
	$(call say,LD,$@)
	@mkdir -p $(@D)
	$(Q)$(CXX) $(LDFLAGS) $< $(HOSTSIM_CAN_LIBS) $(HOSTSIM_LIB) $(TELEM_BRIDGE_LIB) $(TELEM_LIB) $(TELEM_LDLIBS) \
	  $(HOSTSIM_ODE_LIBS) $(HOSTSIM_TOML_LIBS) -lm -o $@
ALL_TARGETS += $(BIN)/hostsim

# hiltable: side-by-side table and acceptance checks of HIL runs (summary.json).
EXTRA_CXXFLAGS_hostsim/tools/hiltable.cpp := -Ihostsim/io
$(BIN)/hiltable: $(BUILD)/obj/hostsim/tools/hiltable.o $(HOSTSIM_IO_LIB)
	$(call say,LD,$@)
	@mkdir -p $(@D)
	$(Q)$(CXX) $(LDFLAGS) $^ -o $@
ALL_TARGETS += $(BIN)/hiltable

# hilsim: the HIL loop in one process (hostsim's plant loop against firmware/core with the designs
# fw-linux links, no bus): screens a design in a second (hostsim/README.md, "hilsim").
EXTRA_CXXFLAGS_hostsim/tools/hilsim.cpp := -Ihostsim/io $(FWCORE_INC) -I$(FWLINUX_DIR) $(CANPROTO_INC)
$(BIN)/hilsim: $(BUILD)/obj/hostsim/tools/hilsim.o $(BUILD)/fwgen/registry.o $(FW_DESIGN_OBJS) $(HOSTSIM_IO_LIB) \
  $(HOSTSIM_LIB) $(FWCORE_LIB) $(CANPROTO_LIB)
	$(call say,LD,$@)
	@mkdir -p $(@D)
	$(Q)$(CXX) $(LDFLAGS) $^ $(HOSTSIM_ODE_LIBS) $(HOSTSIM_TOML_LIBS) -lm -o $@
ALL_TARGETS += $(BIN)/hilsim
TEST_SUITES += tests/hostsim/test_hilsim.sh
TEST_DEPS += $(BIN)/hilsim $(BIN)/hiltable gen

# TEST DOUBLE controller on a real CAN interface (for the HIL scripts' own checks).
HOSTSIM_CTL_DOUBLE := $(BUILD)/tests/hostsim/ctl_double
EXTRA_CXXFLAGS_tests/hostsim/ctl_double_main.cpp := -Ihostsim/sim -Ihostsim/io $(CANLINUX_INC) $(HOSTSIM_ODE_CFLAGS) $(HOSTSIM_TOML_CFLAGS)
$(HOSTSIM_CTL_DOUBLE): $(BUILD)/obj/tests/hostsim/ctl_double_main.o $(HOSTSIM_CAN_LIBS) $(HOSTSIM_LIB)
	$(call say,LD,$@)
	@mkdir -p $(@D)
	$(Q)$(CXX) $(LDFLAGS) $< $(HOSTSIM_CAN_LIBS) $(HOSTSIM_LIB) $(HOSTSIM_ODE_LIBS) $(HOSTSIM_TOML_LIBS) -pthread -o $@
TEST_DEPS += $(HOSTSIM_CTL_DOUBLE)

# --- The HIL run (hostsim/hil/hil.sh through tests/vm/with-vcan) ----------------------------
# make hil SCENARIO=paper_contact [DESIGN=...]: builds everything, one run, plots and table.
# make hil-demo: the paper's scenario for the three designs, the stiffness sweeps and the
# contact-event runs (hil.sh --demo), one table, every figure and every run's telemetry checked
# (hil.sh --check: the last line is "demo: N checks passed, N failed", exit 1 on a failure).
# `make demo` builds everything first, in parallel.
HIL_DEPS   = $(BIN)/hostsim $(BIN)/hiltable $(BIN)/fw-linux $(HC_KEY_C) gen
## make hil [SCENARIO=..] [DESIGN=..]  one HIL run over vcan0 (natively or in the QEMU VM), plots, table
## DESIGN    design `make hil` runs instead of the scenario's own
## make hil-demo  the demo's HIL runs and checks, without its build step
.PHONY: hil hil-demo
hil: $(HIL_DEPS)
	$(Q)BIN=$(BIN) HC_KEY_FILE=$(HC_KEY_FILE) hostsim/hil/hil.sh --out-root $(BUILD)/hil $(SCENARIO)$(if $(DESIGN),:$(DESIGN))
hil-demo: $(HIL_DEPS)
	$(Q)BIN=$(BIN) HC_KEY_FILE=$(HC_KEY_FILE) hostsim/hil/hil.sh --out-root $(BUILD)/hil --demo --check

# The lockstep HIL assertions.
TEST_SUITES += tests/hostsim/test_hil.sh
TEST_DEPS += $(HIL_DEPS)
