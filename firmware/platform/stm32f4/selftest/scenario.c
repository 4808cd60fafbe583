/* scenario.c: see scenario.h. */
#include "scenario.h"

int hc_st_scenario_apply(hc_ctrl *c, uint32_t k)
{
    int failed = 0;
    if (k == 1u) {
        failed += hc_ctrl_command(c, HC_CTRL_CMD_ARM) != 0;
    } else if (k == 2u) {
        failed += hc_ctrl_command(c, HC_CTRL_CMD_RUN) != 0;
    } else if (k == 3u) {
        const float x[2] = {2.0f, HC_ST_Z_SURFACE_M - 0.001f};
        const float f[2] = {0.0f, -10.0f};
        failed += hc_ctrl_set_target(c, x, f, 0.4f) != 0;
    }
    return failed;
}
