# firmware/firmware.mk: the portable core, the glue, the port interface and the Linux platform.
#
# Variables other .mk files (firmware/mcu.mk) build on:
#   FWCORE_SRCS  portable core sources (C99, float32; no I/O, OS, malloc, globals)
#   FWCORE_INC   include flags for the core (the core sees only itself)
#   FWGLUE_SRCS  glue sources: CAN messages <-> core inputs/outputs
#   FWGLUE_INC   include flags for the glue (core, port, can/proto)
#   FWPORT_INC   include flag for the port interface (firmware/port/hc_port.h)
#   FWCORE_LIB   host static library of the core
#   FW_LAYERING  tests/firmware/check-layering.sh NM OBJ...: the symbol check on core objects
#   DESIGNS      generated designs linked into fw-linux (codegen/implementation.mk sets it)

# ---- the operator-command key (SecOC, can/proto/hc_can_secoc.h) --------------------------
#   HC_KEY_DIR   the key's folder, outside the build tree   [$(HOME)/.config/hinfcontact]
#   HC_KEY_FILE  16-byte raw AES-128 key the images are built with       [$(HC_KEY_DIR)/hc_cmac.key]
# Unset, make creates $(HC_KEY_DIR)/hc_cmac.key from /dev/urandom once (folder 0700, file
# 0600) and never overwrites it: `make clean` keeps it, so a board flashed before can still be
# commanded. `make key-new` replaces it (then rebuild and reflash every image). make links
# $(BUILD)/keys/hc_cmac.key to HC_KEY_FILE: the scripts' default key (BIN/../keys/hc_cmac.key)
# is the one the images were built with. firmware/port/gen-key.sh turns it into $(HC_KEY_C) for
# fw-linux and the MCU image. These recipes are silent even with V=1 (no command line or output
# shows the key). Host tools (hostsim, hccmd) read HC_KEY_FILE (or the link) themselves.
## HC_KEY_DIR  the command key's folder, outside the build tree, kept by make clean [~/.config/hinfcontact]
## HC_KEY_FILE  16-byte AES-128 key the images are built with and hccmd signs with [$(HC_KEY_DIR)/hc_cmac.key]
HC_KEY_DIR ?= $(if $(HOME),$(HOME)/.config/hinfcontact,$(error HOME is not set: pass HC_KEY_DIR=<a private folder>))
HC_KEY_DEFAULT := $(HC_KEY_DIR)/hc_cmac.key
HC_KEY_FILE ?= $(HC_KEY_DEFAULT)
HC_KEY_LINK := $(BUILD)/keys/hc_cmac.key
HC_KEY_C    := $(BUILD)/gen/keys/hc_secoc_key.c
HC_KEY_OBJ  := $(BUILD)/fwgen/keys/hc_secoc_key.o
HC_KEY_TEST_OBJ := $(BUILD)/obj/tests/firmware/test_key.o
EXTRA_CFLAGS_tests/firmware/test_key.c := -Ifirmware/port

# Made only when missing (a file target without prerequisites) and never overwritten: `ln`
# fails when another build made it first. A build tree's own key file from before (not yet a
# link) is moved there, so boards flashed with it can still be commanded.
$(HC_KEY_DEFAULT):
	@mkdir -p $(@D) && chmod 700 $(@D)
	@umask 077 && t=$@.tmp.$$$$ && \
	  if [ -f $(HC_KEY_LINK) ] && [ ! -L $(HC_KEY_LINK) ]; then cp $(HC_KEY_LINK) $$t; what='the key of $(HC_KEY_LINK)'; \
	  else head -c 16 /dev/urandom >$$t; what='16 random bytes from /dev/urandom'; fi && \
	  { ln $$t $@ 2>/dev/null && echo "  KEY     $@ ($$what, mode 0600; kept by make clean)"; rm -f $$t; }

.PHONY: key-new fw-key-link
## make key-new   a new random command key in HC_KEY_FILE, replacing the old one (then reflash)
key-new:
	@mkdir -p $(dir $(HC_KEY_FILE)) && chmod 700 $(dir $(HC_KEY_FILE))
	@umask 077 && head -c 16 /dev/urandom >$(HC_KEY_FILE).tmp && mv $(HC_KEY_FILE).tmp $(HC_KEY_FILE)
	@echo '  KEY     $(HC_KEY_FILE) replaced: rebuild and reflash every image (make all mcu)'

fw-key-link: $(if $(filter $(HC_KEY_DEFAULT),$(HC_KEY_FILE)),| $(HC_KEY_DEFAULT))
	@mkdir -p $(dir $(HC_KEY_LINK)) && chmod 700 $(dir $(HC_KEY_LINK))
	@[ "$$(readlink $(HC_KEY_LINK) 2>/dev/null)" = "$(abspath $(HC_KEY_FILE))" ] || ln -sfn $(abspath $(HC_KEY_FILE)) $(HC_KEY_LINK)

.PHONY: fw-key-check
$(HC_KEY_C): firmware/port/gen-key.sh fw-key-check fw-key-link
	@firmware/port/gen-key.sh '$(HC_KEY_FILE)' $@

$(HC_KEY_OBJ): $(HC_KEY_C)
	$(call say,CC,$<)
	@mkdir -p $(@D)
	@umask 077 && $(CC) $(CFLAGS) -Ifirmware/port -c $< -o $@

FWCORE_SRCS := $(sort $(wildcard firmware/core/*.c))
FWCORE_INC  := -Ifirmware/core
FWPORT_INC  := -Ifirmware/port
FWCORE_OBJS := $(FWCORE_SRCS:%.c=$(BUILD)/obj/%.o)
FWCORE_LIB  := $(BUILD)/lib/libhc_fwcore.a
FW_LAYERING := tests/firmware/check-layering.sh

$(foreach s,$(FWCORE_SRCS),$(eval EXTRA_CFLAGS_$(s) := $(FWCORE_INC)))

$(FWCORE_LIB): $(FWCORE_OBJS)
	$(call say,AR,$@)
	@mkdir -p $(@D)
	$(Q)rm -f $@ && ar rcs $@ $^

ALL_TARGETS += $(FWCORE_LIB)

# ---- glue (portable; sees core, port and can/proto) --------------------------------------
FWGLUE_SRCS := $(sort $(wildcard firmware/glue/*.c))
FWGLUE_INC  := $(FWCORE_INC) $(FWPORT_INC) -Ifirmware/glue $(CANPROTO_INC)
FWGLUE_OBJS := $(FWGLUE_SRCS:%.c=$(BUILD)/obj/%.o)
FWGLUE_LIB  := $(BUILD)/lib/libhc_fwglue.a
$(foreach s,$(FWGLUE_SRCS),$(eval EXTRA_CFLAGS_$(s) := $(FWGLUE_INC)))

$(FWGLUE_LIB): $(FWGLUE_OBJS)
	$(call say,AR,$@)
	@mkdir -p $(@D)
	$(Q)rm -f $@ && ar rcs $@ $^

ALL_TARGETS += $(FWGLUE_LIB)

# ---- tests of the core (cmocka) ---------------------------------------------------------
FWTEST_NAMES := test_arm test_comp test_ramp test_ctrl test_closed_loop test_plaus
FWTEST_INC   := $(FWCORE_INC) -Itests/firmware -Wno-double-promotion
$(foreach t,$(FWTEST_NAMES),$(eval EXTRA_CFLAGS_tests/firmware/$(t).c := $(FWTEST_INC)))
EXTRA_CFLAGS_tests/firmware/fw_test_util.c := $(FWTEST_INC)
EXTRA_CFLAGS_tests/firmware/fw_test_plant.c := $(FWTEST_INC)
FWTEST_UTIL := $(BUILD)/obj/tests/firmware/fw_test_util.o $(BUILD)/obj/tests/firmware/fw_test_plant.o

$(FWTEST_NAMES:%=$(BUILD)/tests/firmware/%): $(FWTEST_UTIL) $(FWCORE_LIB)
TEST_SUITES += $(FWTEST_NAMES:%=$(BUILD)/tests/firmware/%)
# fw-linux's timing histogram (header-only firmware/platform/linux/fw_rt_stats.h)
EXTRA_CFLAGS_tests/firmware/test_fw_rt_stats.c := $(FWTEST_INC) -Ifirmware/platform/linux
$(BUILD)/tests/firmware/test_fw_rt_stats: $(FWTEST_UTIL) $(FWCORE_LIB)
TEST_SUITES += $(BUILD)/tests/firmware/test_fw_rt_stats

# glue tests link the glue and can/proto too
FWGLUE_TEST_NAMES := test_app test_cmd_budget test_boot_epoch
$(foreach t,$(FWGLUE_TEST_NAMES),$(eval EXTRA_CFLAGS_tests/firmware/$(t).c := $(FWTEST_INC) $(FWGLUE_INC)))
$(FWGLUE_TEST_NAMES:%=$(BUILD)/tests/firmware/%): $(FWTEST_UTIL) $(FWGLUE_LIB) $(FWCORE_LIB) $(CANPROTO_LIB)
TEST_SUITES += $(FWGLUE_TEST_NAMES:%=$(BUILD)/tests/firmware/%)
# the command key's lifecycle: made once outside build/, kept by clean, replaced by key-new
TEST_SUITES += tests/firmware/test_key_lifecycle.sh

# ---- layering: the core's objects reference only allowed symbols ------------------------
FW_LAYERING_BAD := $(BUILD)/obj/tests/firmware/layering_bad.o
$(BUILD)/tests/firmware/layering: $(FW_LAYERING) $(FW_LAYERING_BAD) $(FWCORE_OBJS) firmware/firmware.mk
	$(call say,GEN,$@)
	@mkdir -p $(@D)
	$(Q)printf '#!/bin/sh\n# generated by firmware/firmware.mk: the layering check of the core objects\nexec %s nm %s %s\n' \
	  '$(abspath $(FW_LAYERING))' '$(abspath $(FW_LAYERING_BAD))' '$(abspath $(FWCORE_OBJS))' >$@ && chmod +x $@

TEST_SUITES += $(BUILD)/tests/firmware/layering

# ---- Linux platform: fw-linux -------------------------------------------------------------
# Needs can/linux (the SocketCAN link) and at least one generated design: `make gen` writes
# $(BUILD)/gen/<name>/compensator.{h,c} for each name in DESIGNS; every one is linked in, and a
# generated registry ($(BUILD)/gen/firmware/hc_design_registry.c) lets --design pick one.
FWLINUX_DIR  := firmware/platform/linux
FWLINUX_INC  := $(FWGLUE_INC) $(CANLINUX_INC) -I$(FWLINUX_DIR)
FWLINUX_OBJ  := $(BUILD)/obj/$(FWLINUX_DIR)/fw_linux.o $(BUILD)/obj/$(FWLINUX_DIR)/epoch_file.o
EXTRA_CFLAGS_$(FWLINUX_DIR)/fw_linux.c := $(FWLINUX_INC)
EXTRA_CFLAGS_$(FWLINUX_DIR)/epoch_file.c := $(FWLINUX_INC)
FW_REGISTRY_C := $(BUILD)/gen/firmware/hc_design_registry.c
FW_DESIGN_OBJS := $(DESIGNS:%=$(BUILD)/fwgen/%/compensator.o)

# Regenerated when DESIGNS changes: written to a temporary, replaced only if different.
.PHONY: fw-registry-check
$(FW_REGISTRY_C): $(FWLINUX_DIR)/gen-registry.sh fw-registry-check
	@mkdir -p $(@D)
	$(Q)$(FWLINUX_DIR)/gen-registry.sh $(DESIGNS) >$@.tmp && \
	  if cmp -s $@.tmp $@; then rm -f $@.tmp; else mv $@.tmp $@ && echo '  GEN     $@'; fi

$(BUILD)/fwgen/registry.o: $(FW_REGISTRY_C) $(DESIGNS:%=$(BUILD)/gen/%/compensator.h)
	$(call say,CC,$<)
	@mkdir -p $(@D)
	$(Q)$(CC) $(CFLAGS) $(FWCORE_INC) -I$(FWLINUX_DIR) -I$(BUILD)/gen -c $< -o $@

$(BUILD)/fwgen/%/compensator.o: $(BUILD)/gen/%/compensator.c
	$(call say,CC,$<)
	@mkdir -p $(@D)
	$(Q)$(CC) $(CFLAGS) $(FWCORE_INC) -I$(<D) -c $< -o $@

FWLINUX_LIBS := $(FWGLUE_LIB) $(FWCORE_LIB) $(CANLINUX_LIB) $(CANPROTO_LIB)

$(BIN)/fw-linux: $(FWLINUX_OBJ) $(BUILD)/fwgen/registry.o $(FW_DESIGN_OBJS) $(HC_KEY_OBJ) $(FWLINUX_LIBS)
	$(call say,LD,$@)
	@mkdir -p $(@D)
	$(Q)$(CC) $(LDFLAGS) -o $@ $^ -lm
ALL_TARGETS += $(BIN)/fw-linux

# The same program over a registry with one test design (tests/firmware/fw_linux_test_design.c),
# for the end-to-end test over a fake CAN socket.
EXTRA_CFLAGS_tests/firmware/fw_linux_test_design.c := $(FWCORE_INC) -I$(FWLINUX_DIR)
EXTRA_CFLAGS_tests/firmware/test_fw_linux.c := $(FWTEST_INC) $(FWGLUE_INC) $(CANLINUX_INC)
FWLINUX_TESTDESIGN := $(BUILD)/tests/firmware/fw-linux-testdesign
$(FWLINUX_TESTDESIGN): $(FWLINUX_OBJ) $(BUILD)/obj/tests/firmware/fw_linux_test_design.o $(HC_KEY_TEST_OBJ) \
  $(FWLINUX_LIBS)
	$(call say,LD,$@)
	@mkdir -p $(@D)
	$(Q)$(CC) $(LDFLAGS) -o $@ $^ -lm
$(BUILD)/tests/firmware/test_fw_linux: $(FWTEST_UTIL) $(CANLINUX_LIB) $(CANPROTO_LIB) | $(FWLINUX_TESTDESIGN)
TEST_SUITES += $(BUILD)/tests/firmware/test_fw_linux
# fw-linux's boot epoch file, in a temporary folder
EXTRA_CFLAGS_tests/firmware/test_epoch_file.c := $(FWTEST_INC) $(FWLINUX_INC)
$(BUILD)/tests/firmware/test_epoch_file: $(BUILD)/obj/$(FWLINUX_DIR)/epoch_file.o $(FWGLUE_LIB) $(CANPROTO_LIB)
TEST_SUITES += $(BUILD)/tests/firmware/test_epoch_file

# ---- generated designs: golden vectors and closed loop, one suite per design --------------
define fw_golden_suite
$(BUILD)/fwgen/$(1)/compensator_golden.o: $(BUILD)/gen/$(1)/compensator_golden.c
	$$(call say,CC,$$<)
	@mkdir -p $$(@D)
	$$(Q)$$(CC) $$(CFLAGS) $$(FWCORE_INC) -I$$(<D) -c $$< -o $$@
$(BUILD)/fwgen/$(1)/test_golden.o: tests/firmware/test_golden.c $(BUILD)/gen/$(1)/compensator.h \
  $(BUILD)/gen/$(1)/compensator_golden.h
	$$(call say,CC,$$<)
	@mkdir -p $$(@D)
	$$(Q)$$(CC) $$(CFLAGS) $$(FWTEST_INC) -I$(BUILD)/gen -DHC_GD_NAME=$(1) \
	  -DHC_GD_UC=$(shell echo $(1) | tr a-z A-Z) \
	  $$(if $$(shell grep -s '_GOLDEN_TOL_SNR_DB' $(BUILD)/gen/$(1)/compensator_golden.h),-DHC_GD_TOL_DEFINED) \
	  -c $$< -o $$@
$(BUILD)/tests/firmware/test_golden_$(1): $(BUILD)/fwgen/$(1)/test_golden.o \
  $(BUILD)/fwgen/$(1)/compensator.o $(BUILD)/fwgen/$(1)/compensator_golden.o $(FWTEST_UTIL) $(FWCORE_LIB)
	$$(call say,LD,$$@)
	@mkdir -p $$(@D)
	$$(Q)$$(CC) $$(LDFLAGS) -o $$@ $$^ -lcmocka -lm
TEST_SUITES += $(BUILD)/tests/firmware/test_golden_$(1)
endef
$(foreach d,$(DESIGNS),$(eval $(call fw_golden_suite,$(d))))
