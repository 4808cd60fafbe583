# hostsim/telemetry.mk: LCM telemetry (hostsim.mk builds the simulator itself). Everything
# lcm-gen writes goes to $(BUILD)/lcm/ (never committed).
#
# For other .mk files (hostsim links the publisher):
#   TELEM_INC     include flags for hc_telem.h and the generated types (and LCM's own)
#   TELEM_LIB     $(BUILD)/lib/libhc_telem.a: publisher + generated C types
#   TELEM_LDLIBS  libraries to link after TELEM_LIB (pkg-config lcm)
#   TELEM_GEN_H   generated headers: make them an order-only prerequisite (| $(TELEM_GEN_H)) of
#                 every object that includes hc_telem.h, so a clean parallel build generates first
#   TELEM_JAR     jar of the Java types for lcm-spy
#   TELEM_TOOLS   lcm2csv, can2lcm, hc-telem-testpub, hc-lcm-record, hc-lcm-follow in $(BIN)

LCM_CFLAGS := $(shell pkg-config --cflags lcm 2>/dev/null)
LCM_LIBS   := $(shell pkg-config --libs lcm 2>/dev/null)
ifeq ($(strip $(LCM_LIBS)),)
  $(warning telemetry: `pkg-config lcm` failed: install liblcm-dev and libglib2.0-dev (make deps))
  LCM_LIBS := -llcm
endif

LCMTYPES      := $(sort $(wildcard hostsim/lcmtypes/*.lcm))
LCMGEN        := hostsim/lcmtypes/lcmgen.sh
LCMGEN_C      := $(BUILD)/lcm/c
LCMGEN_C_SRCS := $(patsubst hostsim/lcmtypes/%.lcm,$(LCMGEN_C)/hinfcontact_%.c,$(LCMTYPES))
LCMGEN_C_HDRS := $(LCMGEN_C_SRCS:.c=.h)
LCMGEN_C_OBJS := $(patsubst $(LCMGEN_C)/%.c,$(BUILD)/lcmobj/%.o,$(LCMGEN_C_SRCS))

TELEM_INC    := -Ihostsim/telemetry -I$(LCMGEN_C) $(LCM_CFLAGS)
# hc_bridge (frames -> telemetry) needs can/proto; can2lcm also can/linux.
TELEM_BRIDGE_LIB := $(BUILD)/lib/libhc_telem_bridge.a
TELEM_LIB    := $(BUILD)/lib/libhc_telem.a
TELEM_LDLIBS := $(LCM_LIBS)
TELEM_GEN_H  := $(LCMGEN_C_HDRS)

# lcm-gen (C). One stamp for all types: lcmgen.sh leaves unchanged files (and their mtimes) alone.
$(BUILD)/lcm/c.stamp: $(LCMTYPES) $(LCMGEN)
	$(call say,LCMGEN,$(BUILD)/lcm/c)
	$(Q)$(LCMGEN) c $(LCMGEN_C) $(LCMTYPES)
	@touch $@
$(LCMGEN_C_SRCS) $(LCMGEN_C_HDRS): $(BUILD)/lcm/c.stamp ;

# lcm-gen's C is third-party code: built with relaxed warnings (it compares function and object
# pointers and has unused parameters), never with our -pedantic.
$(BUILD)/lcmobj/%.o: $(LCMGEN_C)/%.c $(LCMGEN_C_HDRS)
	$(call say,CC,$<)
	@mkdir -p $(@D)
	$(Q)$(CC) -std=gnu99 $(OPT) -Wall -Werror -Wno-unused-parameter -Wno-format $(SAN_WARN) $(LCM_CFLAGS) \
	  -I$(LCMGEN_C) -c $< -o $@

TELEM_LIB_SRCS := hostsim/telemetry/hc_telem.c hostsim/telemetry/lcm_csv.c
TELEM_TOOL_SRCS := hostsim/telemetry/lcm2csv.c hostsim/telemetry/hc_telem_testpub.c \
  hostsim/telemetry/lcm_record.c hostsim/telemetry/lcm_follow.c
TELEM_SRCS     := $(TELEM_LIB_SRCS) $(TELEM_TOOL_SRCS)
$(foreach f,$(TELEM_SRCS),$(eval EXTRA_CFLAGS_$(f) := $(TELEM_INC)))
# every tool: can/linux's input, spawn and command-line helpers (can/linux/README.md)
$(foreach f,$(TELEM_SRCS),$(eval EXTRA_CFLAGS_$(f) += -Ican/linux))
TELEM_OBJS     := $(patsubst %.c,$(BUILD)/obj/%.o,$(TELEM_SRCS))
$(TELEM_OBJS): | $(LCMGEN_C_HDRS)

# lcm_csv reads its logs through can/linux's hc_input (the object is in both archives)
$(TELEM_LIB): $(patsubst %.c,$(BUILD)/obj/%.o,$(TELEM_LIB_SRCS)) $(LCMGEN_C_OBJS) $(BUILD)/obj/can/linux/hc_input.o
	$(call say,AR,$@)
	@mkdir -p $(@D)
	$(Q)rm -f $@ && ar rcs $@ $^

$(BIN)/lcm2csv: $(BUILD)/obj/hostsim/telemetry/lcm2csv.o $(TELEM_LIB) $(CANLINUX_LIB)
	$(call say,LD,$@)
	@mkdir -p $(@D)
	$(Q)$(CC) $(LDFLAGS) $^ -o $@ $(TELEM_LDLIBS)

$(BIN)/hc-telem-testpub: $(BUILD)/obj/hostsim/telemetry/hc_telem_testpub.o $(TELEM_LIB) $(CANLINUX_LIB)
	$(call say,LD,$@)
	@mkdir -p $(@D)
	$(Q)$(CC) $(LDFLAGS) $^ -o $@ $(TELEM_LDLIBS) -lm

$(BIN)/hc-lcm-record: $(BUILD)/obj/hostsim/telemetry/lcm_record.o $(CANLINUX_LIB)
	$(call say,LD,$@)
	@mkdir -p $(@D)
	$(Q)$(CC) $(LDFLAGS) $^ -o $@ $(TELEM_LDLIBS)

# hc-lcm-follow: publishes LCM logs while they are written (the live view of a HIL run in the VM)
$(BIN)/hc-lcm-follow: $(BUILD)/obj/hostsim/telemetry/lcm_follow.o $(CANLINUX_LIB)
	$(call say,LD,$@)
	@mkdir -p $(@D)
	$(Q)$(CC) $(LDFLAGS) $^ -o $@ $(TELEM_LDLIBS)

TELEM_TOOLS := $(BIN)/lcm2csv $(BIN)/hc-telem-testpub $(BIN)/hc-lcm-record $(BIN)/can2lcm \
  $(BIN)/hc-lcm-follow
# The bridge is its own library so that the publisher alone needs no can/.
EXTRA_CFLAGS_hostsim/telemetry/hc_bridge.c := $(TELEM_INC) $(CANPROTO_INC)
EXTRA_CFLAGS_hostsim/telemetry/can2lcm.c := $(TELEM_INC) $(CANLINUX_INC)
$(BUILD)/obj/hostsim/telemetry/hc_bridge.o $(BUILD)/obj/hostsim/telemetry/can2lcm.o: | $(LCMGEN_C_HDRS)
$(TELEM_BRIDGE_LIB): $(BUILD)/obj/hostsim/telemetry/hc_bridge.o
	$(call say,AR,$@)
	@mkdir -p $(@D)
	$(Q)rm -f $@ && ar rcs $@ $^

$(BIN)/can2lcm: $(BUILD)/obj/hostsim/telemetry/can2lcm.o $(TELEM_BRIDGE_LIB) $(TELEM_LIB) \
    $(CANLINUX_LIB) $(CANPROTO_LIB)
	$(call say,LD,$@)
	@mkdir -p $(@D)
	$(Q)$(CC) $(LDFLAGS) $^ -o $@ $(TELEM_LDLIBS) -lm

ALL_TARGETS += $(TELEM_LIB) $(TELEM_BRIDGE_LIB) $(TELEM_TOOLS)

# ---- tests/telemetry -----------------------------------------------------------------------
TELEM_TEST_BIN := $(BUILD)/tests/telemetry
TELEM_CTESTS   := test_lcmtypes test_telem test_lcm_csv
$(foreach t,$(TELEM_CTESTS),$(eval EXTRA_CFLAGS_tests/telemetry/$(t).c := $(TELEM_INC)))
$(patsubst %,$(BUILD)/obj/tests/telemetry/%.o,$(TELEM_CTESTS)): | $(LCMGEN_C_HDRS)
$(patsubst %,$(TELEM_TEST_BIN)/%,$(TELEM_CTESTS)): $(TELEM_LIB)
TEST_LDLIBS_telemetry := $(TELEM_LDLIBS)

TEST_SUITES += $(patsubst %,$(TELEM_TEST_BIN)/%,$(TELEM_CTESTS))
EXTRA_CFLAGS_tests/telemetry/test_lcm_csv.c += -DLCM2CSV='"$(BIN)/lcm2csv"'
# it runs the tool through can/linux's hc_spawn (argv, no shell)
EXTRA_CFLAGS_tests/telemetry/test_lcm_csv.c += -Ican/linux
$(TELEM_TEST_BIN)/test_lcm_csv: $(CANLINUX_LIB)
TEST_DEPS += $(TELEM_TOOLS)

# ---- Java types for lcm-spy -----------------------------------------------------------------
LCM_JAR      := /usr/share/java/lcm.jar
JCHART2D_JAR := /usr/share/java/jchart2d.jar
TELEM_JAR    := $(BUILD)/lcm/hinfcontact_types.jar
## JAVAC     Java compiler of the lcm-spy types jar [javac]
JAVAC        ?= javac

$(TELEM_JAR): $(LCMTYPES) $(LCMGEN)
	$(call say,JAR,$@)
	@command -v $(JAVAC) >/dev/null || { echo 'telemetry: javac not found: install default-jdk-headless' >&2; exit 1; }
	$(Q)rm -rf $(BUILD)/lcm/java && $(LCMGEN) java $(BUILD)/lcm/java/src $(LCMTYPES)
	$(Q)$(JAVAC) -nowarn -encoding UTF-8 -cp $(LCM_JAR) -d $(BUILD)/lcm/java/classes \
	  $$(find $(BUILD)/lcm/java/src -name '*.java' | sort)
	$(Q)jar cf $@ -C $(BUILD)/lcm/java/classes .

ALL_TARGETS += $(TELEM_JAR)
TEST_DEPS += $(TELEM_JAR)

# HcSpy: lcm-spy with the race of its decoded views fixed and its channel table (received,
# undecodable) written to a file on request (hostsim/telemetry/HcSpy.java); spy.sh runs it.
HC_SPY := $(BUILD)/lcm/hcspy/lcm/spy/HcSpy.class
$(HC_SPY): hostsim/telemetry/HcSpy.java $(TELEM_JAR)
	$(call say,JAVAC,$@)
	@mkdir -p $(BUILD)/lcm/hcspy
	$(Q)$(JAVAC) -Xlint:all -Werror -encoding UTF-8 -cp $(LCM_JAR):$(TELEM_JAR) -d $(BUILD)/lcm/hcspy $<
ALL_TARGETS += $(HC_SPY)
TEST_DEPS += $(HC_SPY)

# `make spy`: lcm-spy with the project types, on the multicast URL (LCM_DEFAULT_URL if set).
# `make spy LOG=build/hil/<scenario>/run.lcm` also replays that log into it.
## make spy [LOG=run.lcm]  lcm-spy with the project types; LOG also replays that log into it
.PHONY: spy
spy: $(TELEM_JAR) $(HC_SPY)
	$(Q)TELEM_JAR=$(TELEM_JAR) SPY_LOG=$(LOG) hostsim/telemetry/spy.sh
TEST_SUITES += tests/telemetry/spy_headless.sh
# hc-lcm-follow on logs written while it follows them; a real HIL run watched live through it.
TEST_SUITES += tests/telemetry/lcm_follow.sh tests/telemetry/hil_live.sh
TEST_DEPS += $(BIN)/hc-lcm-follow
# hil.sh relays the runs live (hc-lcm-follow) and plot.sh draws from the log (lcm2csv).
hil hil-demo: $(TELEM_TOOLS)

# hc_bridge test: links can/proto
EXTRA_CFLAGS_tests/telemetry/test_bridge.c := $(TELEM_INC) $(CANPROTO_INC)
$(BUILD)/obj/tests/telemetry/test_bridge.o: | $(LCMGEN_C_HDRS)
$(TELEM_TEST_BIN)/test_bridge: $(TELEM_BRIDGE_LIB) $(TELEM_LIB) $(CANPROTO_LIB)
TEST_SUITES += $(TELEM_TEST_BIN)/test_bridge

# can2lcm tool test: writes candump logs with can/linux, runs $(BIN)/can2lcm
EXTRA_CFLAGS_tests/telemetry/test_can2lcm.c := $(TELEM_INC) $(CANLINUX_INC) -DCAN2LCM='"$(BIN)/can2lcm"'
$(BUILD)/obj/tests/telemetry/test_can2lcm.o: | $(LCMGEN_C_HDRS)
$(TELEM_TEST_BIN)/test_can2lcm: $(TELEM_LIB) $(CANLINUX_LIB) $(CANPROTO_LIB) | $(BIN)/can2lcm
TEST_SUITES += $(TELEM_TEST_BIN)/test_can2lcm

# can2lcm live on vcan0 (tests/vm/with-vcan) against canplayer
EXTRA_CFLAGS_tests/telemetry/make_candump.c := $(CANLINUX_INC)
$(TELEM_TEST_BIN)/make_candump: $(CANLINUX_LIB) $(CANPROTO_LIB)
TEST_DEPS += $(TELEM_TEST_BIN)/make_candump
TEST_SUITES += tests/telemetry/can2lcm_vcan.sh
