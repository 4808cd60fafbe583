/* make_candump: writes a candump log of N control steps of the protocol to stdout, frames
 * packed with can/proto from known values and formatted with can/linux (test input for
 * can2lcm; `canplayer -I` replays it onto vcan0). Step k at t0 + k ms: SENSOR_1/2 (seq k),
 * TORQUE (echo k, tau = (0.5 + 0.005 k, -1) N m), every 20th step the four telemetry frames,
 * every 100th the heartbeat.   usage: make_candump N */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>

#include "hc_candump.h"

static void out(int64_t t_us, const hc_can_frame *f)
{
    char buf[HC_CANDUMP_LINE_MAX];
    if (hc_candump_format(buf, sizeof buf, t_us * 1000, "vcan0", f) < 0) exit(1);
    fputs(buf, stdout);
}

int main(int argc, char **argv)
{
    int n = argc == 2 ? atoi(argv[1]) : 0;
    if (n <= 0) {
        fputs("usage: make_candump N\n", stderr);
        return 2;
    }
    const int64_t t0 = 1700000000000000LL;
    for (int k = 0; k < n; k++) {
        int64_t t = t0 + 1000LL * k;
        hc_can_frame f[2];
        hc_msg_sensor_a a = {(uint8_t)(k & 15), {1.0f, -2.0f}, {0.0f, -10.0f}};
        hc_msg_sensor_b b = {(uint8_t)(k & 15), {0.1f, -0.1f}};
        if (hc_can_pack_sensor(&a, &b, f) != 2) return 1;
        out(t + 50, &f[0]);
        out(t + 150, &f[1]);
        hc_msg_torque tq = {(uint8_t)(k & 15), (uint8_t)(k & 15), 2, 0, 0,
                            {0.5f + 0.005f * (float)(k % 1000), -1.0f}};
        if (hc_can_pack_torque(&tq, &f[0]) < 0) return 1;
        out(t + 400, &f[0]);
        if (k % 20 == 0) {
            uint8_t s = (uint8_t)((k / 20) & 15);
            hc_msg_telem_pos p = {s, {1e-6f * (float)(k % 1000), -0.002f}};
            hc_msg_telem_force fo = {s, {0.0f, -0.5f}, 120};
            hc_msg_telem_comp c = {s, {0.0f, 0.05f}};
            hc_msg_telem_counters cn = {s, 0, 0, 0};
            if (hc_can_pack_telem_pos(&p, &f[0]) < 0) return 1;
            out(t + 500, &f[0]);
            if (hc_can_pack_telem_force(&fo, &f[0]) < 0) return 1;
            out(t + 520, &f[0]);
            if (hc_can_pack_telem_comp(&c, &f[0]) < 0) return 1;
            out(t + 540, &f[0]);
            if (hc_can_pack_telem_counters(&cn, &f[0]) < 0) return 1;
            out(t + 560, &f[0]);
        }
        if (k % 100 == 0) {
            hc_msg_heartbeat h = {(uint8_t)((k / 100) & 15), 2, 0, HC_PROTOCOL_VERSION,
                                  (uint32_t)k};
            if (hc_can_pack_heartbeat(&h, &f[0]) < 0) return 1;
            out(t + 600, &f[0]);
        }
    }
    return fflush(stdout) == 0 ? 0 : 1;
}
