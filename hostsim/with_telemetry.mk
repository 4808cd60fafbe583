# hostsim/with_telemetry.mk: the hostsim binary. A separate file so that it is read after
# hostsim/telemetry.mk (the Makefile includes hostsim/*.mk sorted) and can link the LCM
# publisher (TELEM_LIB) when the telemetry folder provides it.

ifneq ($(HOSTSIM_CAN_LIBS),)
ifneq ($(TELEM_LIB),)
# hostsim feeds every bus frame through hc_bridge (TELEM_BRIDGE_LIB), the decoder of can2lcm.
EXTRA_CXXFLAGS_hostsim/main.cpp := -Ihostsim/io $(CANLINUX_INC) $(TELEM_INC) -DHOSTSIM_WITH_LCM=1
HOSTSIM_MAIN_LIBS := $(TELEM_BRIDGE_LIB) $(TELEM_LIB) $(TELEM_LDLIBS)
$(BUILD)/obj/hostsim/main.o: | $(TELEM_GEN_H)
else
EXTRA_CXXFLAGS_hostsim/main.cpp := -Ihostsim/io $(CANLINUX_INC) -DHOSTSIM_WITH_LCM=0
HOSTSIM_MAIN_LIBS :=
endif

$(BIN)/hostsim: $(BUILD)/obj/hostsim/main.o $(HOSTSIM_CAN_LIBS) $(HOSTSIM_LIB) $(filter %.a,$(HOSTSIM_MAIN_LIBS))
	$(call say,LD,$@)
	@mkdir -p $(@D)
	$(Q)$(CXX) $(LDFLAGS) $< $(HOSTSIM_CAN_LIBS) $(HOSTSIM_LIB) $(HOSTSIM_MAIN_LIBS) $(HOSTSIM_ODE_LIBS) $(HOSTSIM_TOML_LIBS) -lm -o $@

ALL_TARGETS += $(BIN)/hostsim
endif
