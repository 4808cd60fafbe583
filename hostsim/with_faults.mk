# hostsim/with_faults.mk: fault injection (hostsim/faults/README.md): the table tool, `make faults`
# and the fault suite of `make test`.
# (named with_ so it is read after hostsim.mk, whose HOSTSIM_IO_LIB and HIL_FW it uses).

ifneq ($(HOSTSIM_IO_LIB),)
EXTRA_CXXFLAGS_hostsim/tools/faulttable.cpp := -Ihostsim/io -Ihostsim/sim $(CANLINUX_INC) $(HOSTSIM_ODE_CFLAGS) $(HOSTSIM_TOML_CFLAGS)
$(BIN)/faulttable: $(BUILD)/obj/hostsim/tools/faulttable.o $(HOSTSIM_CAN_LIBS) $(HOSTSIM_LIB)
	$(call say,LD,$@)
	@mkdir -p $(@D)
	$(Q)$(CXX) $(LDFLAGS) $< $(HOSTSIM_CAN_LIBS) $(HOSTSIM_LIB) $(HOSTSIM_ODE_LIBS) $(HOSTSIM_TOML_LIBS) -o $@
ALL_TARGETS += $(BIN)/faulttable

FAULTS_DEPS = $(BIN)/hostsim $(BIN)/faulttable $(HIL_FW) $(if $(DESIGNS),gen)
.PHONY: faults
# make faults [CASES="burst_3 crc"]: every case (or those) in one VM boot, the table and
# build/faults/summary.json, checked against the required behaviour.
faults: $(FAULTS_DEPS)
	$(Q)BIN=$(BIN) hostsim/faults/faults.sh --check --out-root $(BUILD)/faults $(CASES)

ifneq ($(and $(HIL_FW),$(DESIGNS)),)
TEST_SUITES += tests/hostsim/test_faults.sh
TEST_DEPS += $(FAULTS_DEPS)
endif
endif
