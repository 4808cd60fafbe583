# firmware/mcu.mk: the Cortex-M4F (STM32F405) images and their tests.
#   make mcu           flash image $(BUILD)/mcu/hinfcontact.{elf,bin,hex,map}, prints flash/RAM use
#   make flash         programs it through OpenOCD (ST-Link), clear error without openocd/probe
#   make mcu-selftest  QEMU netduinoplus2 image running the real core; compared with the host
#                      build of the same self-test, instruction counts per region
# The cross build has its own object tree ($(BUILD)/mcu/obj) and flags; nothing here touches
# the host rules except the host half of the self-test, built with the generic rules.

.PHONY: mcu-selftest

MCU_DIR   := firmware/platform/stm32f4
MCU_OUT   := $(BUILD)/mcu
MCU_CC    := $(CROSS)gcc
MCU_OBJCOPY := $(CROSS)objcopy
MCU_SIZE  := $(CROSS)size
MCU_NM    := $(CROSS)nm
MCU_ARCH  := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
MCU_CFLAGS := $(MCU_ARCH) $(CSTD) -O2 -g $(WARN) $(DEPFLAGS) -fstack-usage \
  -ffunction-sections -fdata-sections --specs=nano.specs
MCU_ASFLAGS := $(MCU_ARCH) -g $(DEPFLAGS)
# No startup files (startup.S is ours), newlib-nano's libc/libm, no syscalls library: any
# reference to _sbrk/_write fails the link, and the linker script asserts malloc is absent.
MCU_LDFLAGS := $(MCU_ARCH) --specs=nano.specs -nostartfiles -T $(MCU_DIR)/stm32f405.ld \
  -Wl,--gc-sections -Wl,--no-warn-rwx-segments
MCU_LDLIBS := -lm

MCU_CPPFLAGS := -I$(MCU_DIR) -Ifirmware/core -Ican/proto

$(MCU_OUT)/obj/%.o: %.c
	$(call say,MCU-CC,$<)
	@mkdir -p $(@D)
	$(Q)$(MCU_CC) $(MCU_CFLAGS) $(MCU_CPPFLAGS) $(MCU_EXTRA_CPPFLAGS) -c $< -o $@

$(MCU_OUT)/obj/%.o: %.S
	$(call say,MCU-AS,$<)
	@mkdir -p $(@D)
	$(Q)$(MCU_CC) $(MCU_ASFLAGS) -c $< -o $@

mcu_objs = $(patsubst %,$(MCU_OUT)/obj/%.o,$(basename $(1)))

# ---- the QEMU self-test image ---------------------------------------------------------------
# The core's sources come from firmware/firmware.mk (FWCORE_SRCS), built here a second time
# with the cross compiler.
MCU_CORE_SRCS := $(if $(FWCORE_SRCS),$(FWCORE_SRCS),$(sort $(wildcard firmware/core/*.c)))
MCU_PROTO_SRCS := $(CANPROTO_SRC)
MCU_ST_DIR := $(MCU_DIR)/selftest
MCU_ST_PORTABLE := $(MCU_ST_DIR)/selftest.c $(MCU_ST_DIR)/selftest_core.c $(MCU_ST_DIR)/scenario.c \
  $(MCU_ST_DIR)/st_design.c $(MCU_ST_DIR)/st_design_pi.c
MCU_ST_GEN := $(MCU_OUT)/gen/st_sequence.c
MCU_EXTRA_CPPFLAGS := -I$(MCU_ST_DIR)
MCU_ST_SRCS := $(MCU_DIR)/startup.S $(MCU_DIR)/clock.c $(MCU_DIR)/board_qemu.c \
  $(MCU_DIR)/semihost.c $(MCU_DIR)/qemu/probe.S $(MCU_ST_DIR)/selftest_mcu.c \
  $(MCU_ST_PORTABLE) $(MCU_CORE_SRCS) $(MCU_PROTO_SRCS)
MCU_ST_ELF := $(MCU_OUT)/selftest/hinfcontact-selftest.elf

$(MCU_ST_ELF): $(call mcu_objs,$(MCU_ST_SRCS) $(MCU_ST_GEN)) $(MCU_DIR)/stm32f405.ld
	$(call say,MCU-LD,$@)
	@mkdir -p $(@D)
	$(Q)$(MCU_CC) $(MCU_LDFLAGS) -Wl,-Map=$(@:.elf=.map) -o $@ $(filter %.o,$^) $(MCU_LDLIBS)

# Host builds of the same portable sources (generic rules), with the core and self-test paths.
MCU_ST_HOST_INC := -Ifirmware/core -Ican/proto -I$(MCU_ST_DIR)
$(foreach s,$(MCU_ST_PORTABLE) $(MCU_ST_DIR)/selftest_host.c $(MCU_ST_DIR)/record.c $(MCU_ST_DIR)/plant.c,\
  $(eval EXTRA_CFLAGS_$(s) := $(MCU_ST_HOST_INC)))
MCU_HOST_CORE_OBJS := $(MCU_CORE_SRCS:%.c=$(BUILD)/obj/%.o)
host_objs = $(patsubst %.c,$(BUILD)/obj/%.o,$(1))

# The recorder: the host core in closed loop with the plant writes the replayed sequence.
MCU_ST_RECORD := $(MCU_OUT)/host/mcu-selftest-record
$(MCU_ST_RECORD): $(call host_objs,$(MCU_ST_DIR)/record.c $(MCU_ST_DIR)/plant.c $(MCU_ST_DIR)/scenario.c \
  $(MCU_ST_DIR)/st_design.c $(MCU_ST_DIR)/st_design_pi.c) $(MCU_HOST_CORE_OBJS) $(CANPROTO_LIB)
	$(call say,LD,$@)
	@mkdir -p $(@D)
	$(Q)$(CC) $(LDFLAGS) -o $@ $^ -lm

$(MCU_ST_GEN): $(MCU_ST_RECORD)
	$(call say,GEN,$@)
	@mkdir -p $(@D)
	$(Q)$(MCU_ST_RECORD) $@.tmp && mv $@.tmp $@

$(MCU_OUT)/host/obj/st_sequence.o: $(MCU_ST_GEN)
	$(call say,CC,$<)
	@mkdir -p $(@D)
	$(Q)$(CC) $(CFLAGS) -I$(MCU_ST_DIR) -Ican/proto -c $< -o $@

# The host half: the same portable self-test source compiled by gcc for x86-64.
MCU_ST_HOST := $(BIN)/mcu-selftest-host
$(MCU_ST_HOST): $(call host_objs,$(MCU_ST_PORTABLE) $(MCU_ST_DIR)/selftest_host.c) \
  $(MCU_OUT)/host/obj/st_sequence.o $(MCU_HOST_CORE_OBJS) $(CANPROTO_LIB)
	$(call say,LD,$@)
	@mkdir -p $(@D)
	$(Q)$(CC) $(LDFLAGS) -o $@ $^ -lm

# The instruction-count plugin (host shared object loaded by qemu-system-arm).
MCU_PLUGIN := $(MCU_OUT)/qemu/libinsncount.so
$(MCU_PLUGIN): $(MCU_DIR)/qemu/insncount.c $(MCU_DIR)/qemu/qemu_plugin_api.h
	$(call say,CC-SO,$@)
	@mkdir -p $(@D)
	$(Q)$(CC) -std=c11 -O2 -g -Wall -Wextra -Werror -shared -fPIC -o $@ $<

MCU_ST_COMPARE := $(BIN)/mcu-selftest-compare
$(MCU_ST_COMPARE): $(BUILD)/obj/tests/firmware/mcu_selftest_compare.o
	$(call say,LD,$@)
	@mkdir -p $(@D)
	$(Q)$(CC) $(LDFLAGS) -o $@ $^ -lm

MCU_ST_DEPS := $(MCU_ST_ELF) $(MCU_ST_HOST) $(MCU_PLUGIN) $(MCU_ST_COMPARE)

# The suite: a two-line wrapper in $(BUILD) so the script knows BUILD and CROSS.
MCU_ST_SUITE := $(MCU_OUT)/mcu-selftest-suite
$(MCU_ST_SUITE): firmware/mcu.mk | $(MCU_ST_DEPS)
	@mkdir -p $(@D)
	$(Q)printf '#!/bin/sh\n# generated by firmware/mcu.mk: runs the QEMU self-test suite\nexec tests/firmware/mcu_selftest.sh "%s" "%s"\n' '$(BUILD)' '$(CROSS)' >$@
	$(Q)chmod +x $@

mcu-selftest: $(MCU_ST_SUITE) $(MCU_ST_DEPS)
	$(Q)$(MCU_ST_SUITE)

TEST_SUITES += $(MCU_ST_SUITE)
TEST_DEPS += $(MCU_ST_DEPS)

-include $(shell find $(MCU_OUT)/obj -name '*.d' 2>/dev/null)

# ---- host tests of the drivers against fake register blocks -----------------------------------
MCU_HOST_INC := -I$(MCU_DIR) -Ican/proto
EXTRA_CFLAGS_$(MCU_DIR)/bxcan.c := $(MCU_HOST_INC)
EXTRA_CFLAGS_$(MCU_DIR)/tim.c := $(MCU_HOST_INC)
EXTRA_CFLAGS_tests/firmware/mcu_bxcan_test.c := $(MCU_HOST_INC)
$(BIN)/tests/firmware/mcu_bxcan_test: $(BUILD)/obj/tests/firmware/mcu_bxcan_test.o \
  $(BUILD)/obj/$(MCU_DIR)/bxcan.o $(BUILD)/obj/$(MCU_DIR)/tim.o
	$(call say,LD,$@)
	@mkdir -p $(@D)
	$(Q)$(CC) $(LDFLAGS) -o $@ $^ -lcmocka
TEST_SUITES += $(BIN)/tests/firmware/mcu_bxcan_test
