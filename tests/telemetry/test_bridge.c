/* test_bridge.c: hc_bridge, CAN frames -> HC_CONTROLLER / HC_BUS. The frames are built with
 * can/proto's pack functions from known physical values; the bridge must give those values back
 * (within the signals' resolution), count lost, corrupted and late frames exactly as they were
 * injected, and compute rates and bus load from the frame times and the wire length of each
 * frame. The wire length itself is checked by hand (CRC-15 check value, a worked frame) and by
 * the no-stuffing / worst-case-stuffing bounds. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "hc_bridge.h"
#include "hc_can_e2e.h"

static void crc15_check_value(void **state)
{
    (void)state;
    /* CRC-15/CAN catalogue check value: "123456789" -> 0x059E */
    const uint8_t s[] = "123456789";
    assert_int_equal(hc_bridge_crc15(s, 72), 0x059E);
    const uint8_t zero[4] = {0};
    assert_int_equal(hc_bridge_crc15(zero, 19), 0); /* init 0: zeros stay zero */
}

static void frame_bits_by_hand(void **state)
{
    (void)state;
    /* ID 0x000, len 0: SOF + 11 ID + RTR IDE r0 + 4 DLC = 19 zeros, CRC-15 of zeros = 0: 34 zeros.
     * A stuff bit (1) after every 5 zeros, each starting a new run: after zeros 5, 10, 15, 20,
     * 25, 30 -> 6 stuff bits. 34 + 6 + CRC delim 1 + ACK 2 + EOF 7 + IFS 3 = 53. */
    hc_can_frame f = {0, 0, {0}};
    assert_int_equal(hc_bridge_frame_bits(&f), 53);
    f.id = 0x800;
    assert_int_equal(hc_bridge_frame_bits(&f), -EINVAL);
    f.id = 1; f.len = 9;
    assert_int_equal(hc_bridge_frame_bits(&f), -EINVAL);
    assert_int_equal(hc_bridge_frame_bits(NULL), -EINVAL);
}

static void frame_bits_bounds(void **state)
{
    (void)state;
    srand(1);
    for (int k = 0; k < 20000; k++) {
        hc_can_frame f;
        f.id = (uint32_t)(rand() & 0x7ff);
        f.len = (uint8_t)(rand() % 9);
        for (int i = 0; i < 8; i++) f.data[i] = (k & 1) ? (uint8_t)rand() : (uint8_t)((rand() & 1) * 0xff);
        int bits = hc_bridge_frame_bits(&f);
        int stuffable = 34 + 8 * f.len;
        int lo = 47 + 8 * f.len, hi = lo + (stuffable - 1) / 4;
        if (bits < lo || bits > hi) fail_msg("frame %03x len %d: %d bits, want %d..%d", f.id, f.len, bits, lo, hi);
    }
}

/* One control step k at t = k ms: sensors (seq k), torque (echo k), and every 20th step the
 * four telemetry frames, every 100th the heartbeat. */
typedef struct step_opts {
    int drop_torque, corrupt_sensor2, late_torque;
} step_opts;

static hc_can_frame frames[16];
static int64_t times[16];

static int make_step(int k, step_opts o)
{
    int n = 0;
    int64_t t = 1700000000000000LL + 1000LL * k;
    hc_msg_sensor_a a = {(uint8_t)(k & 15), {1.0f, -2.0f}, {0.0f, -10.0f}};
    hc_msg_sensor_b b = {(uint8_t)(k & 15), {0.1f, -0.1f}};
    assert_int_equal(hc_can_pack_sensor(&a, &b, &frames[n]), 2);
    if (o.corrupt_sensor2) frames[n + 1].data[3] ^= 0x10;
    times[n] = t + 10; times[n + 1] = t + 150; n += 2;
    hc_msg_torque tq = {(uint8_t)(k & 15), (uint8_t)((o.late_torque ? k - 1 : k) & 15), 2, 0, 0,
                        {0.005f * (float)k, -0.01f * (float)k}};
    if (!o.drop_torque) {
        assert_true(hc_can_pack_torque(&tq, &frames[n]) > 0);
        times[n++] = t + 400;
    }
    if (k % 20 == 0) {
        uint8_t s = (uint8_t)((k / 20) & 15);
        hc_msg_telem_pos p = {s, {1e-6f * (float)k, -2e-6f * (float)k}};
        hc_msg_telem_force fo = {s, {0.01f * (float)(k / 20), -0.5f}, (uint16_t)(100 + k / 20)};
        hc_msg_telem_comp c = {s, {0.25f, -0.01f * (float)(k / 20)}};
        hc_msg_telem_counters cn = {s, 3, 4, 5};
        assert_true(hc_can_pack_telem_pos(&p, &frames[n]) > 0); times[n++] = t + 500;
        assert_true(hc_can_pack_telem_force(&fo, &frames[n]) > 0); times[n++] = t + 520;
        assert_true(hc_can_pack_telem_comp(&c, &frames[n]) > 0); times[n++] = t + 540;
        assert_true(hc_can_pack_telem_counters(&cn, &frames[n]) > 0); times[n++] = t + 560;
    }
    if (k % 100 == 0) {
        hc_msg_heartbeat h = {(uint8_t)((k / 100) & 15), 2, 7, HC_PROTOCOL_VERSION, (uint32_t)k};
        assert_true(hc_can_pack_heartbeat(&h, &frames[n]) > 0);
        times[n++] = t + 600;
    }
    return n;
}

static void decodes_what_was_packed(void **state)
{
    (void)state;
    static hc_bridge b;
    hc_bridge_config cfg = {1000, 100000, 1000000};
    assert_int_equal(hc_bridge_init(&b, &cfg), 0);
    int n_ctl = 0, n_bus = 0;
    int64_t bits_window = 0;
    hinfcontact_controller_t last;
    memset(&last, 0, sizeof last);
    for (int k = 0; k < 300; k++) {
        int n = make_step(k, (step_opts){0, 0, 0});
        for (int i = 0; i < n; i++) {
            hinfcontact_controller_t c;
            hinfcontact_bus_t bus;
            int due = hc_bridge_feed(&b, times[i], &frames[i], &c, &bus);
            if (due & HC_BRIDGE_CONTROLLER) {
                assert_int_equal(frames[i].id, HC_CAN_ID_TORQUE);
                assert_int_equal(c.utime, times[i]);
                assert_int_equal(c.echo_seq, k & 15);
                assert_int_equal(c.torque_frames, k + 1);
                assert_true(fabs(c.tau_nm[0] - 0.005 * k) < 1e-4);
                assert_true(fabs(c.tau_nm[1] + 0.01 * k) < 1e-4);
                assert_int_equal(c.mode, 2);
                last = c;
                n_ctl++;
            }
            if (due & HC_BRIDGE_BUS) {
                /* periods end on t0 + m ms, t0 the first frame (step 0's sensor_1) */
                assert_int_equal(bus.utime, 1700000000000010LL + 1000LL * (n_bus + 1));
                n_bus++;
            }
            if (k >= 200) bits_window += hc_bridge_frame_bits(&frames[i]);
        }
    }
    assert_int_equal(n_ctl, 300);
    assert_int_equal(n_bus, 299); /* the last frame of step 299 is before t0 + 300 ms */
    /* last telemetry at k = 280: x_e = (280e-6, -560e-6) m; f_e = (0.14, -0.5) N; loop 114 us;
     * comp = (0.25, -0.14); counters 3, 4; heartbeat at k = 200: fault 7, uptime 0.2 s. */
    assert_true(fabs(last.x_e_m[0] - 280e-6) < 1e-6);
    assert_true(fabs(last.x_e_m[1] + 560e-6) < 1e-6);
    assert_true(fabs(last.f_e_n[0] - 0.14) < 0.005);
    assert_true(fabs(last.f_e_n[1] + 0.5) < 0.005);
    assert_true(last.loop_time_us == 114.0);
    assert_true(fabs(last.comp_y_m_s2[0] - 0.25) < 0.005);
    assert_true(fabs(last.comp_y_m_s2[1] + 0.14) < 0.005);
    assert_int_equal(last.rx_errors, 3);
    assert_int_equal(last.overruns, 4);
    assert_int_equal(last.telemetry_frames, 4 * 15); /* k = 0, 20, ..., 280 */
    assert_int_equal(last.heartbeat_frames, 3);
    assert_int_equal(last.fault_code, 7);
    assert_int_equal(last.protocol_version, HC_PROTOCOL_VERSION);
    assert_true(fabs(last.uptime_s - 0.2) < 1e-9);

    /* Bus as of step 299's start + 1 ms - 1 us: the window (t - 100 ms, t] holds steps 200..299. */
    hinfcontact_bus_t bus;
    int64_t t = 1700000000000000LL + 1000LL * 300 - 1;
    hc_bridge_bus(&b, t, &bus);
    assert_true(bus.window_s == 0.1);
    assert_int_equal(bus.n_ids, 8); /* sensor x2, torque, heartbeat, 4 telemetry */
    const uint32_t want_ids[] = {0x010, 0x011, 0x020, 0x100, 0x110, 0x111, 0x112, 0x113};
    for (int i = 0; i < 8; i++) assert_int_equal(bus.id[i], want_ids[i]);
    assert_true(bus.frames_per_s[0] == 1000.0);  /* 100 sensor_1 frames in 0.1 s */
    assert_true(bus.frames_per_s[2] == 1000.0);
    assert_true(bus.frames_per_s[4] == 50.0);    /* telemetry every 20 ms: 5 in the window */
    assert_true(bus.frames_per_s[3] == 10.0);    /* heartbeat: 1 (k = 200) */
    assert_int_equal(bus.frames[0], 300);
    for (int i = 0; i < bus.n_ids; i++) {
        assert_int_equal(bus.lost[i], 0);
        assert_int_equal(bus.crc_errors[i], 0);
    }
    assert_int_equal(bus.bad_frames, 0);
    assert_int_equal(bus.late, 0);
    assert_true(fabs(bus.bus_load - (double)bits_window / (1e6 * 0.1)) < 1e-12);
    /* 100 steps of 2 x 8-byte sensor + 7-byte torque (~118-135 bits each) + telemetry: 34-40% */
    assert_true(bus.bus_load > 0.3 && bus.bus_load < 0.45);
}

static void counts_injected_faults(void **state)
{
    (void)state;
    static hc_bridge b;
    hc_bridge_config cfg = {1000, 100000, 1000000};
    assert_int_equal(hc_bridge_init(&b, &cfg), 0);
    int n_ctl = 0;
    for (int k = 1; k <= 100; k++) {
        step_opts o = {k == 50, k == 30 || k == 31, k == 70};
        int n = make_step(k, o);
        for (int i = 0; i < n; i++)
            if (hc_bridge_feed(&b, times[i], &frames[i], NULL, NULL) & HC_BRIDGE_CONTROLLER) n_ctl++;
    }
    /* 100 steps, one torque frame dropped. The late one (k = 70) is a valid frame (its own
     * counter is right) answering step 69: accepted, published, counted late. */
    assert_int_equal(n_ctl, 99);
    hinfcontact_bus_t bus;
    hc_bridge_bus(&b, 1700000000000000LL + 101000LL, &bus);
    assert_int_equal(bus.id[2], HC_CAN_ID_TORQUE);
    assert_int_equal(bus.lost[2], 1);         /* k = 50 dropped */
    assert_int_equal(bus.frames[2], 99);
    assert_int_equal(bus.id[1], HC_CAN_ID_SENSOR_2);
    assert_int_equal(bus.crc_errors[1], 2);   /* k = 30, 31 corrupted */
    /* lost counts the counter gap between accepted frames, so the two frames dropped for their
     * CRC show there too (can/proto's E2E definition) */
    assert_int_equal(bus.lost[1], 2);
    assert_int_equal(bus.frames[1], 100);
    assert_int_equal(bus.late, 1);
    assert_int_equal(bus.bad_frames, 0);
}

/* CMD_FV (the firmware's command freshness report): the rejection counts of its REJECTIONS
 * report reach the controller channel, published with the next torque frame; an FV report
 * changes no count. */
static void decodes_cmd_fv(void **state)
{
    (void)state;
    static hc_bridge b;
    hc_bridge_config cfg = {1000, 100000, 1000000};
    assert_int_equal(hc_bridge_init(&b, &cfg), 0);
    hc_msg_cmd_fv v = {1, HC_CMD_FV_REJECTIONS, 0, 17, 1000, 0};
    hc_msg_cmd_fv w = {2, 3, 42, 0, 0, 0};
    hc_msg_torque tq = {0, 0, 1, 0, 0, {0.0f, 0.0f}};
    hc_can_frame f;
    hinfcontact_controller_t c;
    hinfcontact_bus_t bus;
    assert_int_equal(hc_can_pack_cmd_fv(&v, &f), 8);
    assert_int_equal(hc_bridge_feed(&b, 1000, &f, &c, &bus) & HC_BRIDGE_CONTROLLER, 0);
    assert_int_equal(hc_can_pack_cmd_fv(&w, &f), 8);
    assert_int_equal(hc_bridge_feed(&b, 1050, &f, &c, &bus) & HC_BRIDGE_CONTROLLER, 0);
    assert_true(hc_can_pack_torque(&tq, &f) > 0);
    assert_true(hc_bridge_feed(&b, 1100, &f, &c, &bus) & HC_BRIDGE_CONTROLLER);
    assert_int_equal(c.cmd_fv_frames, 2);
    assert_int_equal(c.cmds_forged, 17);
    assert_int_equal(c.cmds_stale, 1000);
}

static void unknown_ids_and_bad_config(void **state)
{
    (void)state;
    static hc_bridge b;
    hc_bridge_config bad = {0, 100000, 1000000};
    assert_int_equal(hc_bridge_init(&b, &bad), -EINVAL);
    hc_bridge_config cfg = {1000, 100000, 500000};
    assert_int_equal(hc_bridge_init(&b, &cfg), 0);
    hc_can_frame f = {0x7ff, 2, {1, 2}};
    for (int k = 0; k < 20; k++) {
        f.id = (uint32_t)(0x700 + k); /* 20 IDs: 16 slots, 4 beyond */
        hc_bridge_feed(&b, 1000 + k, &f, NULL, NULL);
    }
    hinfcontact_bus_t bus;
    hc_bridge_bus(&b, 2000, &bus);
    assert_int_equal(bus.n_ids, 16);
    assert_int_equal(bus.id[15], 0x70f);
    assert_int_equal(bus.bad_frames, 20);  /* unknown IDs */
    assert_int_equal(bus.bitrate_bps, 500000);
    assert_int_equal(b.id_overflow, 4);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(crc15_check_value),
        cmocka_unit_test(frame_bits_by_hand),
        cmocka_unit_test(frame_bits_bounds),
        cmocka_unit_test(decodes_what_was_packed),
        cmocka_unit_test(counts_injected_faults),
        cmocka_unit_test(decodes_cmd_fv),
        cmocka_unit_test(unknown_ids_and_bad_config),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
