# hostsim/faults.mk: fault injection (hostsim/faults/README.md): the table tool, `make faults`
# and the fault suite of `make test`. Reads hostsim/hostsim.mk's libraries.

EXTRA_CXXFLAGS_hostsim/tools/faulttable.cpp := -Ihostsim/io -Ihostsim/sim $(CANLINUX_INC) $(HOSTSIM_ODE_CFLAGS) $(HOSTSIM_TOML_CFLAGS)
$(BIN)/faulttable: $(BUILD)/obj/hostsim/tools/faulttable.o $(HOSTSIM_CAN_LIBS) $(HOSTSIM_LIB)
	$(call say,LD,$@)
	@mkdir -p $(@D)
	$(Q)$(CXX) $(LDFLAGS) $< $(HOSTSIM_CAN_LIBS) $(HOSTSIM_LIB) $(HOSTSIM_ODE_LIBS) $(HOSTSIM_TOML_LIBS) -o $@
ALL_TARGETS += $(BIN)/faulttable

FAULTS_DEPS = $(BIN)/hostsim $(BIN)/faulttable $(BIN)/fw-linux gen
## make faults [CASES="burst_3 crc"]  the fault-injection cases in one VM boot, table and summary.json
.PHONY: faults
# make faults [CASES="burst_3 crc"]: every case (or those) in one VM boot, the table and
# build/faults/summary.json, checked against the required behaviour.
faults: $(FAULTS_DEPS)
	$(Q)BIN=$(BIN) hostsim/faults/faults.sh --check --out-root $(BUILD)/faults $(CASES)

TEST_SUITES += tests/hostsim/test_faults.sh
TEST_DEPS += $(FAULTS_DEPS)
