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
