# can/can.mk: the bus protocol (can/README.md). Portable proto library, the Linux link and
# candump logger, the tools (candbc, candecode, canbudget) and their tests.
#
# Provides to other .mk files:
#   CANPROTO_LIB  $(BUILD)/lib/libhc_canproto.a   portable C99 (firmware, MCU build, hostsim)
#   CANPROTO_INC  -Ican/proto
#   CANLINUX_LIB  $(BUILD)/lib/libhc_canlinux.a   SocketCAN link + candump log/parse (Linux)
#   CANLINUX_INC  -Ican/linux -Ican/proto
# Link order: $(CANLINUX_LIB) $(CANPROTO_LIB) -lm

CANPROTO_INC := -Ican/proto
CANLINUX_INC := -Ican/linux -Ican/proto
CPPFLAGS_can := -Ican/proto -Ican/linux
CANPROTO_LIB := $(BUILD)/lib/libhc_canproto.a
CANLINUX_LIB := $(BUILD)/lib/libhc_canlinux.a

CANPROTO_SRC := can/proto/hc_can_table.c can/proto/hc_can_msgs.c can/proto/hc_can_e2e.c
CANPROTO_OBJ := $(CANPROTO_SRC:%.c=$(BUILD)/obj/%.o)

$(CANPROTO_LIB): $(CANPROTO_OBJ)
	$(call say,AR,$@)
	@mkdir -p $(@D)
	$(Q)rm -f $@ && ar rcs $@ $^

ALL_TARGETS += $(CANPROTO_LIB)

# Tests (C, cmocka)
CPPFLAGS_tests += -Ican/proto -Ican/linux

$(BIN)/test_can_proto: $(BUILD)/obj/tests/can/test_proto.o $(CANPROTO_LIB)
	$(call say,LD,$@)
	@mkdir -p $(@D)
	$(Q)$(CC) $(LDFLAGS) -o $@ $^ -lcmocka -lm

TEST_SUITES += $(BIN)/test_can_proto

CANLINUX_SRC := can/linux/hc_can_link.c can/linux/hc_candump.c
CANLINUX_OBJ := $(CANLINUX_SRC:%.c=$(BUILD)/obj/%.o)
# can/linux sources define _GNU_SOURCE themselves (the generic rule is -std=c99 -pedantic)

$(CANLINUX_LIB): $(CANLINUX_OBJ)
	$(call say,AR,$@)
	@mkdir -p $(@D)
	$(Q)rm -f $@ && ar rcs $@ $^

ALL_TARGETS += $(CANLINUX_LIB)

$(BIN)/test_can_link: $(BUILD)/obj/tests/can/test_link.o $(CANLINUX_LIB) $(CANPROTO_LIB)
	$(call say,LD,$@)
	@mkdir -p $(@D)
	$(Q)$(CC) $(LDFLAGS) -o $@ $^ -lcmocka -lm

$(BIN)/test_can_candump: $(BUILD)/obj/tests/can/test_candump.o $(CANLINUX_LIB) $(CANPROTO_LIB)
	$(call say,LD,$@)
	@mkdir -p $(@D)
	$(Q)$(CC) $(LDFLAGS) -o $@ $^ -lcmocka -lm

TEST_SUITES += $(BIN)/test_can_link $(BIN)/test_can_candump

# Host tools (C++17)
CANTOOLS_CXXFLAGS :=
$(BIN)/candbc: $(BUILD)/obj/can/tools/candbc.o $(BUILD)/obj/can/tools/dbc_writer.o $(CANPROTO_LIB)
	$(call say,LD,$@)
	@mkdir -p $(@D)
	$(Q)$(CXX) $(LDFLAGS) -o $@ $^ -lm

$(BIN)/candecode: $(BUILD)/obj/can/tools/candecode.o $(BUILD)/obj/can/tools/dbc_writer.o \
		$(CANLINUX_LIB) $(CANPROTO_LIB)
	$(call say,LD,$@)
	@mkdir -p $(@D)
	$(Q)$(CXX) $(LDFLAGS) -o $@ $^ -lm

$(BIN)/canbudget: $(BUILD)/obj/can/tools/canbudget.o $(CANPROTO_LIB)
	$(call say,LD,$@)
	@mkdir -p $(@D)
	$(Q)$(CXX) $(LDFLAGS) -o $@ $^ -lm

# The DBC, derived from the table (generated; never committed)
CAN_DBC := $(BUILD)/can/hinfcontact.dbc
$(CAN_DBC): $(BIN)/candbc
	$(call say,GEN,$@)
	@mkdir -p $(@D)
	$(Q)$(BIN)/candbc -o $@

ALL_TARGETS += $(BIN)/candbc $(BIN)/candecode $(BIN)/canbudget $(CAN_DBC)

EXTRA_CXXFLAGS_tests/can/test_dbc.cpp := -DHC_DBC_PATH='"$(CAN_DBC)"'
$(BUILD)/obj/tests/can/test_dbc.o: $(CAN_DBC)
$(BIN)/test_can_dbc: $(BUILD)/obj/tests/can/test_dbc.o $(CANPROTO_LIB)
	$(call say,LD,$@)
	@mkdir -p $(@D)
	$(Q)$(CXX) $(LDFLAGS) -o $@ $^ -lgtest -lgtest_main -pthread -lm

TEST_SUITES += $(BIN)/test_can_dbc
TEST_DEPS += $(CAN_DBC)
