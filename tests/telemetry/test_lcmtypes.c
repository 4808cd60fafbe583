/* test_lcmtypes.c: encode/decode round trips of every telemetry type (hostsim/lcmtypes), checked
 * against the LCM wire format itself (8-byte fingerprint, then every field big-endian in
 * declaration order, booleans one byte) rather than against earlier output of the code. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "hinfcontact_bus_t.h"
#include "hinfcontact_controller_t.h"
#include "hinfcontact_truth_t.h"

/* Fills n bytes of a field with a pattern derived from a seed that is a valid value for any
 * scalar type (no NaN doubles: every byte 0x11..0x7f keeps the exponent below all-ones). */
static void fill(void *p, size_t n, unsigned seed)
{
    unsigned char *b = p;
    for (size_t i = 0; i < n; i++) b[i] = (unsigned char)(0x11u + (seed * 31u + i * 7u) % 0x6fu);
}

/* Big-endian 64-bit at b. */
static uint64_t be64(const uint8_t *b)
{
    uint64_t v = 0;
    for (int i = 0; i < 8; i++) v = (v << 8) | b[i];
    return v;
}

static uint64_t double_bits(double d)
{
    uint64_t u;
    memcpy(&u, &d, sizeof u);
    return u;
}

/* Field sizes by hand from the .lcm files: int64 8, double 8, int32 4, int8 1, boolean 1. */
enum {
    TRUTH_SIZE = 8 /* fingerprint */ + 3 * 8 /* utime seq step */ + 8 /* t_s */ +
                 3 * 2 * 8 /* q qd tau */ + 2 * 8 /* x z */ + 2 * 2 * 8 /* f_contact f_sensor */ +
                 8 /* penetration */ + 1 /* in_contact */ + 8 /* z_surface */ +
                 2 * 8 /* x_d z_d */ + 2 * 8 /* f_d */ + 8 /* fz_peak */,
    CONTROLLER_SIZE = 8 + 2 * 8 /* utime seq */ + 8 /* torque_frames */ + 1 + 1 /* seqs */ +
                      2 * 8 /* tau */ + 1 + 1 + 1 /* mode saturated fault */ +
                      8 /* telemetry_frames */ + 3 * 2 * 8 /* x_e f_e comp_y */ +
                      8 /* loop_time */ + 4 + 4 /* rx_errors overruns */ +
                      8 /* heartbeat_frames */ + 4 + 4 /* fault_code version */ + 8 /* uptime */,
    BUS_SIZE = 8 + 2 * 8 + 8 /* window */ + 4 /* n_ids */ + 16 * 4 /* id */ +
               16 * 8 * 4 /* frames_per_s frames lost crc_errors */ + 3 * 8 /* bad late ovfl */ +
               8 /* load */ + 4 /* bitrate */
};

static void truth_round_trip(void **state)
{
    (void)state;
    hinfcontact_truth_t in, out;
    memset(&in, 0, sizeof in);
    memset(&out, 0, sizeof out);
    fill(&in.step, sizeof in.step, 1);
    in.utime = 0x0102030405060708LL;
    in.seq = 42;
    in.t_s = 1.0;
    for (int i = 0; i < 2; i++) {
        fill(&in.q_rad[i], 8, 10u + (unsigned)i);
        fill(&in.qd_rad_s[i], 8, 12u + (unsigned)i);
        fill(&in.tau_nm[i], 8, 14u + (unsigned)i);
        fill(&in.f_contact_n[i], 8, 16u + (unsigned)i);
        fill(&in.f_sensor_n[i], 8, 18u + (unsigned)i);
        fill(&in.f_d_n[i], 8, 20u + (unsigned)i);
    }
    fill(&in.x_m, 8, 2); fill(&in.z_m, 8, 3); fill(&in.penetration_m, 8, 4);
    in.in_contact = 1;
    fill(&in.z_surface_m, 8, 5); fill(&in.x_d_m, 8, 6); fill(&in.z_d_m, 8, 7);
    fill(&in.fz_peak_n, 8, 8);

    int size = hinfcontact_truth_t_encoded_size(&in);
    assert_int_equal(size, TRUTH_SIZE);
    uint8_t buf[TRUTH_SIZE + 8];
    memset(buf, 0xA5, sizeof buf);
    assert_int_equal(hinfcontact_truth_t_encode(buf, 0, size, &in), size);
    for (size_t i = (size_t)size; i < sizeof buf; i++) assert_int_equal(buf[i], 0xA5); /* canary */
    /* Wire format: utime right after the fingerprint, big-endian; then seq; t_s is the 4th. */
    assert_int_equal(be64(buf + 8), 0x0102030405060708ULL);
    assert_int_equal(be64(buf + 16), 42);
    assert_int_equal(be64(buf + 32), double_bits(1.0));
    assert_int_equal(be64(buf + 32), 0x3FF0000000000000ULL);

    assert_int_equal(hinfcontact_truth_t_decode(buf, 0, size, &out), size);
    assert_memory_equal(&in, &out, sizeof in);
    /* Every truncation is refused. */
    for (int n = 0; n < size; n++) assert_true(hinfcontact_truth_t_decode(buf, 0, n, &out) < 0);
}

static void controller_round_trip(void **state)
{
    (void)state;
    hinfcontact_controller_t in, out;
    memset(&in, 0, sizeof in);
    memset(&out, 0, sizeof out);
    in.utime = -1; /* all ones on the wire */
    in.seq = 7;
    fill(&in.torque_frames, 8, 1);
    in.torque_seq = 15;
    in.echo_seq = -3;
    for (int i = 0; i < 2; i++) {
        fill(&in.tau_nm[i], 8, 30u + (unsigned)i);
        fill(&in.x_e_m[i], 8, 32u + (unsigned)i);
        fill(&in.f_e_n[i], 8, 34u + (unsigned)i);
        fill(&in.comp_y_m_s2[i], 8, 36u + (unsigned)i);
    }
    in.mode = 3; in.saturated = 1; in.fault = 1;
    fill(&in.telemetry_frames, 8, 2);
    in.loop_time_us = 123.5;
    in.rx_errors = -7; in.overruns = 0x7fffffff;
    fill(&in.heartbeat_frames, 8, 3);
    in.fault_code = 9; in.protocol_version = 1;
    in.uptime_s = 3600.25;

    int size = hinfcontact_controller_t_encoded_size(&in);
    assert_int_equal(size, CONTROLLER_SIZE);
    uint8_t buf[CONTROLLER_SIZE];
    assert_int_equal(hinfcontact_controller_t_encode(buf, 0, size, &in), size);
    assert_int_equal(be64(buf + 8), UINT64_MAX);
    /* torque_seq and echo_seq are the two bytes after utime, seq, torque_frames. */
    assert_int_equal(buf[32], 15);
    assert_int_equal(buf[33], 0xFD);
    assert_int_equal(hinfcontact_controller_t_decode(buf, 0, size, &out), size);
    assert_memory_equal(&in, &out, sizeof in);
    for (int n = 0; n < size; n++)
        assert_true(hinfcontact_controller_t_decode(buf, 0, n, &out) < 0);
}

static void bus_round_trip(void **state)
{
    (void)state;
    hinfcontact_bus_t in, out;
    memset(&in, 0, sizeof in);
    memset(&out, 0, sizeof out);
    in.utime = 1700000000123456LL;
    in.seq = 1;
    in.window_s = 0.5;
    in.n_ids = 16;
    for (int i = 0; i < 16; i++) {
        in.id[i] = 0x010 + i;
        in.frames_per_s[i] = 1000.0 - i;
        fill(&in.frames[i], 8, 40u + (unsigned)i);
        fill(&in.lost[i], 8, 60u + (unsigned)i);
        fill(&in.crc_errors[i], 8, 80u + (unsigned)i);
    }
    in.bad_frames = 3; in.late = 4; in.rx_overflow = 5;
    in.bus_load = 0.3;
    in.bitrate_bps = 1000000;

    int size = hinfcontact_bus_t_encoded_size(&in);
    assert_int_equal(size, BUS_SIZE);
    uint8_t buf[BUS_SIZE];
    assert_int_equal(hinfcontact_bus_t_encode(buf, 0, size, &in), size);
    /* n_ids after utime, seq, window_s; then id[0] = 0x010 big-endian. */
    assert_int_equal(buf[32], 0); assert_int_equal(buf[35], 16);
    assert_int_equal(buf[36], 0); assert_int_equal(buf[39], 0x10);
    /* the last field: bitrate 1000000 = 0x000F4240 */
    assert_int_equal(buf[size - 4], 0x00); assert_int_equal(buf[size - 3], 0x0F);
    assert_int_equal(buf[size - 2], 0x42); assert_int_equal(buf[size - 1], 0x40);
    assert_int_equal(hinfcontact_bus_t_decode(buf, 0, size, &out), size);
    assert_memory_equal(&in, &out, sizeof in);
    for (int n = 0; n < size; n++) assert_true(hinfcontact_bus_t_decode(buf, 0, n, &out) < 0);
}

/* The fingerprint keeps one type's bytes from decoding as another. */
static void fingerprints_distinguish_types(void **state)
{
    (void)state;
    int64_t h[3] = {__hinfcontact_truth_t_get_hash(), __hinfcontact_controller_t_get_hash(),
                    __hinfcontact_bus_t_get_hash()};
    assert_true(h[0] != h[1] && h[1] != h[2] && h[0] != h[2]);

    hinfcontact_bus_t bus;
    memset(&bus, 0, sizeof bus);
    uint8_t buf[BUS_SIZE];
    assert_int_equal(hinfcontact_bus_t_encode(buf, 0, BUS_SIZE, &bus), BUS_SIZE);
    assert_int_equal(be64(buf), (uint64_t)h[2]);
    hinfcontact_truth_t truth;
    hinfcontact_controller_t ctl;
    assert_true(hinfcontact_truth_t_decode(buf, 0, BUS_SIZE, &truth) < 0);
    assert_true(hinfcontact_controller_t_decode(buf, 0, BUS_SIZE, &ctl) < 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(truth_round_trip),
        cmocka_unit_test(controller_round_trip),
        cmocka_unit_test(bus_round_trip),
        cmocka_unit_test(fingerprints_distinguish_types),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
