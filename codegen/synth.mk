# codegen/synth.mk: the hinfgen tool and `make gen` (issue 3). Kept apart from codegen.mk so that
# it is read after codegen/implementation.mk (sorted include): HINFGEN_EXTRA_OBJS, filled by the
# implementation stages (branch emit), is then complete when the link rule below is read.

HINFGEN_SRCS := codegen/hinfgen/main.cpp codegen/hinfgen/synthesis_stage.cpp
HINFGEN_OBJS := $(HINFGEN_SRCS:%.cpp=$(BUILD)/obj/%.o)
HINFGEN_EXTRA_OBJS ?=

$(BIN)/hinfgen: $(HINFGEN_OBJS) $(HINFGEN_EXTRA_OBJS) $(HC_SYNTH_LIB) $(HC_NUMERICS_LIB)
	$(call say,LD,$@)
	@mkdir -p $(@D)
	$(Q)$(CXX) $(LDFLAGS) $^ -o $@

ALL_TARGETS += $(BIN)/hinfgen

# make gen: synthesize SPEC into $(BUILD)/gen/<name>/ (name from the spec).
# (the specs in DESIGNS are built by the pattern rule in implementation.mk; SPEC only if it is another)
gen: $(BIN)/hinfgen
	$(Q)$(if $(filter $(SPEC),$(DESIGNS:%=codegen/specs/%.toml)),true,$(BIN)/hinfgen --spec $(SPEC) --out-root $(BUILD)/gen)
