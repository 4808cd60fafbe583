/* fw_linux_test_design.c: a design registry for the fw-linux end-to-end test, with one test
 * design written here (not generated): a constant gain H = 0.01 I (the test compensator of
 * test_closed_loop.c: s^2 + 60 s + 400 + h E, stable with margin x234 on h at E = 1e5 N/m). */
#include "hc_design_registry.h"

static const float test_gain_d[4] = {0.01f, 0.0f, 0.0f, 0.01f};

static const hc_design test_gain_design = {
    HC_DESIGN_ABI, "test_gain", 0.001f, 1, 0, 0, 0, 0, test_gain_d, 0,
    {400.0f, 400.0f}, {60.0f, 60.0f}, {150.0f, 150.0f}, 1.0e6f};

const hc_design_entry hc_design_registry[] = {{"test_gain", &test_gain_design}};
const unsigned hc_design_registry_n = 1u;
