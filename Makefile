# hinfcontact: one non-recursive Makefile. Each folder contributes .mk files (the include list
# below) that append to the variables of this file; nothing recurses.
#
# `make help` lists every target and variable: it prints the "##" lines of this file and of
# every .mk file, in include order. A target or variable gets one where it is defined:
#   ## make NAME [ARGS]   what it does
#   ## VAR   what it sets [default]
# (tests/tools/test_help.sh fails when a .PHONY target or a ?= variable has none).

## BUILD     out-of-tree output folder [build]
## V         1 prints every command; default is quiet [0]
## CROSS     cross toolchain prefix for the MCU target [arm-none-eabi-]
## SPEC      design spec that `make gen` synthesizes [codegen/specs/lee_yae_example.toml]
## SCENARIO  HIL scenario that `make hil` runs [paper_contact]
## VM_ACCEL  QEMU accelerator of the vcan runner's VM (kvm hangs here) [tcg]
## SANITIZE  1 builds host code with ASan + UBSan, by clang (with its own BUILD; tests/sanitize.mk) [0]
## OPT       optimization and debug flags of the host build [-O2 -g; -O1 -g with SANITIZE=1]
## TEST_JOBS parallel jobs of the builds of test, check and demo (unless make was given -j) [CPU count]
BUILD    ?= build
V        ?= 0
CROSS    ?= arm-none-eabi-
SPEC     ?= codegen/specs/lee_yae_example.toml
SCENARIO ?= paper_contact
VM_ACCEL ?= tcg
# ccache is used when installed (not required; CI builds without it).
CCACHE   := $(shell command -v ccache 2>/dev/null)
comma    := ,
space    := $(subst ,, )
# ccache reuses a compile that read a precompiled header only with these two sloppiness flags
# (ccache(1), "Precompiled headers"); they are added to the user's own for this build's compiles.
ifneq ($(CCACHE),)
  CCACHE_SLOPPINESS_OWN := $(subst $(comma),$(space),$(shell $(CCACHE) --get-config sloppiness 2>/dev/null))
  export CCACHE_SLOPPINESS := $(subst $(space),$(comma),$(sort $(CCACHE_SLOPPINESS_OWN) pch_defines time_macros))
endif
CC       := $(CCACHE) gcc
CXX      := $(CCACHE) g++

# Debian packages this project needs, one list in one place. `make deps` installs the missing
# ones (as root) or prints the exact apt-get line (as non-root). Grow it here, nowhere else.
DEB_PACKAGES := build-essential pkg-config libeigen3-dev libtomlplusplus-dev libcli11-dev \
  libcmocka-dev googletest libgtest-dev libode-dev liblcm-dev liblcm-java liblcm-bin \
  libglib2.0-dev libjchart2d-java default-jre-headless can-utils gcc-arm-none-eabi \
  libnewlib-arm-none-eabi qemu-system-arm qemu-system-x86 gnuplot-nox xvfb imagemagick \
  busybox-static cpio kmod iproute2 clang libfuzzer-14-dev libclang-rt-14-dev \
  xdotool default-jdk-headless default-jre openocd liburdfdom-dev liborocos-kdl-dev

ifeq ($(V),1)
  Q :=
  say = @true
else
  Q := @
  say = @printf '  %-7s %s\n' $(1) $(2)
endif

WARN     := -Wall -Wextra -Werror -Wshadow -Wdouble-promotion -Wformat=2 -Wundef
CSTD     := -std=c99 -pedantic
CXXSTD   := -std=c++17
DEPFLAGS  = -MMD -MP
OPT      ?= -O2 -g
# SANITIZE=1: every host object and link gets ASan + UBSan, at -O1 (Eigen-heavy codegen tests);
# `make test` drives it in a separate tree through tests/sanitize.mk.
SANITIZE ?= 0
ifeq ($(SANITIZE),1)
  # clang: 42% less CPU time than gcc 12 for this tree (codegen/sampled/sampled_loop.cpp, 12.5 s
  # against 21.5 s user; the sanitized tree's cold build is the largest part of `make test`).
  # UBSan's checks are gcc's: clang's pointer-overflow also flags Eigen 3.4's zero-size blocks
  # (Block.h offsets a matrix's null data pointer; hinfgen stopped there), which gcc's does not,
  # and float-cast-overflow is not in gcc's -fsanitize=undefined. Its warnings go to the build
  # log without failing it: -Werror is the gcc tree's.
  SAN_FLAGS := -fsanitize=address,undefined -fno-sanitize=pointer-overflow,float-cast-overflow \
    -fno-sanitize-recover=all -fno-omit-frame-pointer
  OPT := -O1 -g
  CC  := $(CCACHE) clang
  CXX := $(CCACHE) clang++
  # clang records the headers' mtimes in a PCH; ccache needs that off to reuse one (ccache(1))
  PCH_CXXFLAGS := -Xclang -fno-pch-timestamp
  SAN_WARN := -Wno-error
endif
CFLAGS   := $(CSTD) $(OPT) $(WARN) $(DEPFLAGS) -ffunction-sections -fdata-sections $(SAN_FLAGS) $(SAN_WARN)
CXXFLAGS := $(CXXSTD) $(OPT) -Wall -Wextra -Werror -Wshadow $(DEPFLAGS) $(SAN_FLAGS) $(SAN_WARN)
LDFLAGS  := -Wl,--gc-sections $(SAN_FLAGS)

BIN := $(BUILD)/bin

# Filled in by the folder .mk files.
ALL_TARGETS :=
TEST_SUITES :=      # executables that print cmocka/gtest-style summaries; run by `make test`
TEST_DEPS   :=      # extra things that must exist before tests run
DEMO_STEPS  :=
CLEAN_EXTRA :=

.DEFAULT_GOAL := all
.PHONY: all gen clean deps help
.DELETE_ON_ERROR:

# $(eval $(call use_pch,HEADER,SOURCES)): see the precompiled header rule below.
define use_pch
$(foreach s,$(2),$(eval EXTRA_CXXFLAGS_$(s) += -include $(BUILD)/obj/$(1)))
$(2:%.cpp=$(BUILD)/obj/%.o): $(BUILD)/obj/$(1).gch
endef

# Every .mk file, in the order they build on each other's variables (each file's header names
# what it provides). A missing or renamed file is an error.
include can/can.mk
include codegen/codegen.mk codegen/implementation.mk
include firmware/firmware.mk firmware/mcu.mk
include hostsim/telemetry.mk hostsim/hostsim.mk hostsim/faults.mk
include tests/vm.mk tests/bench.mk tests/fuzz.mk tests/tests.mk tests/sanitize.mk

## make all       build host tools, firmware (Linux), generated designs and their tests' tools
all: $(ALL_TARGETS)

## make help      this list
help:
	@awk '/^## / { sub(/^## /, "  "); print }' $(MAKEFILE_LIST)

## make deps      check/install the Debian packages of DEB_PACKAGES (as root; else prints the apt line)
deps:
	$(Q)tests/tools/deps.sh $(DEB_PACKAGES)

# Parallel builds by default: the CPU count, unless make was given -j.
TEST_JOBS ?= $(shell nproc 2>/dev/null || echo 2)
PARALLEL   = $(if $(filter -j%,$(MAKEFLAGS)),,-j$(TEST_JOBS))

## make clean     remove $(BUILD)
clean:
	rm -rf $(BUILD) $(CLEAN_EXTRA)

# Generic compile rules: objects mirror the source tree under $(BUILD)/obj.
$(BUILD)/obj/%.o: %.c
	$(call say,CC,$<)
	@mkdir -p $(@D)
	$(Q)$(CC) $(CFLAGS) $(CPPFLAGS_$(firstword $(subst /, ,$<))) $(EXTRA_CFLAGS_$<) -c $< -o $@

$(BUILD)/obj/%.o: %.cpp
	$(call say,CXX,$<)
	@mkdir -p $(@D)
	$(Q)$(CXX) $(CXXFLAGS) $(CPPFLAGS_$(firstword $(subst /, ,$<))) $(EXTRA_CXXFLAGS_$<) -c $< -o $@

# Precompiled headers. A folder's .mk names a header and the C++ sources that use it with
# $(eval $(call use_pch,HEADER,SOURCES)). HEADER compiles once per tree to $(BUILD)/obj/HEADER.gch
# with the flags the generic rule gives a source at HEADER's path, which must be those of SOURCES
# (the flags that differ between them are -I and -Wno-* only); each source is compiled with
# -include $(BUILD)/obj/HEADER (gcc and clang take the .gch beside that name) and depends on the
# .gch, whose own -MMD file lists the headers it read. No header lies beside the .gch, so one that
# does not match the flags is a build error, never a silent parse of everything.
$(BUILD)/obj/%.hpp.gch: %.hpp
	$(call say,PCH,$<)
	@mkdir -p $(@D)
	$(Q)$(CXX) $(CXXFLAGS) $(PCH_CXXFLAGS) $(CPPFLAGS_$(firstword $(subst /, ,$<))) $(EXTRA_CXXFLAGS_$<) -x c++-header $< -o $@

# One rule for every test program: tests/<dir>/<name>.c or .cpp builds to
# $(BUILD)/tests/<dir>/<name>, linked from its object, the objects and libraries its folder's .mk
# lists as prerequisites (`$(BUILD)/tests/can/test_proto: $(CANPROTO_LIB)`), cmocka for C or
# GoogleTest for C++, then TEST_LDLIBS_<dir> (ODE, LCM, ...).
TEST_FRAMEWORK_C   := -lcmocka
TEST_FRAMEWORK_CXX := -lgtest -lgtest_main -pthread
$(BUILD)/tests/%: $(BUILD)/obj/tests/%.o
	$(call say,LD,$@)
	@mkdir -p $(@D)
	$(Q)$(CXX) $(LDFLAGS) -o $@ $(filter %.o %.a,$^) \
	  $(if $(wildcard tests/$*.cpp),$(TEST_FRAMEWORK_CXX),$(TEST_FRAMEWORK_C)) \
	  $(TEST_LDLIBS_$(firstword $(subst /, ,$*))) -lm
# Objects of test programs are intermediate in that chain; keep them (no relink of everything
# after an edit of one file).
.SECONDARY:

-include $(shell find $(BUILD)/obj -name '*.d' 2>/dev/null)
