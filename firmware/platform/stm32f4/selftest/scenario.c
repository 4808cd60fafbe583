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

int hc_st_input_from_frames(const hc_can_frame f[2], hc_ctrl_input *in)
{
    hc_msg_sensor_a a;
    hc_msg_sensor_b b;
    const int rc = hc_can_unpack_sensor(&f[0], &f[1], &a, &b);
    in->fresh = rc == 0;
    if (rc != 0) {
        return rc;
    }
    in->seq = a.seq;
    for (int i = 0; i < 2; ++i) {
        in->q_rad[i] = a.q_rad[i];
        in->f_n[i] = a.f_n[i];
        in->qd_rad_s[i] = b.qd_rad_s[i];
    }
    return 0;
}

int hc_st_torque_frame(const hc_ctrl_output *out, uint8_t tx_seq, hc_can_frame *f)
{
    hc_msg_torque m;
    m.seq = (uint8_t)(tx_seq & 15u);
    m.echo_seq = out->echo_seq;
    m.mode = out->mode;
    m.saturated = out->saturated;
    m.fault = out->fault != 0u;
    m.tau_nm[0] = out->tau_nm[0];
    m.tau_nm[1] = out->tau_nm[1];
    return hc_can_pack_torque(&m, f);
}
