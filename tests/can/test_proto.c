/* test_proto.c: can/proto against independent truth: the CRC catalogue and AUTOSAR vectors,
 * golden frames whose bytes were worked out by hand from the table's layout (arithmetic in the
 * comments; the CRC byte of each golden frame was computed by a separate bitwise Python
 * implementation, whose catalogue check "123456789" -> 0x4B was verified), every unpack error
 * path, round trips over random in-range values, saturation on pack. */
#include <errno.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "hc_can_e2e.h"
#include "hc_can_msgs.h"
#include "hc_can_table.h"

/* "123#1122" -> frame */
static hc_can_frame F(const char *s)
{
    hc_can_frame f;
    const char *h = strchr(s, '#');
    size_t i;
    memset(&f, 0, sizeof f);
    f.id = (uint32_t)strtoul(s, NULL, 16);
    f.len = (uint8_t)(strlen(h + 1) / 2);
    assert_true(f.len <= sizeof f.data); /* a CAN frame holds 8 bytes (UBSan found a 9-byte vector) */
    for (i = 0; i < f.len; ++i) {
        char b[3] = { h[1 + 2 * i], h[2 + 2 * i], 0 };
        f.data[i] = (uint8_t)strtoul(b, NULL, 16);
    }
    return f;
}

static void print_frame(const char *what, const hc_can_frame *f)
{
    int i;
    printf("%s %03X#", what, (unsigned)f->id);
    for (i = 0; i < f->len; ++i) {
        printf("%02X", f->data[i]);
    }
    printf("\n");
}

static void assert_frame_eq(const hc_can_frame *want, const hc_can_frame *got)
{
    int same = want->id == got->id && want->len == got->len &&
               memcmp(want->data, got->data, want->len) == 0;
    int i;
    for (i = got->len; i < 8; ++i) {
        same = same && got->data[i] == 0; /* unused bytes zero */
    }
    if (!same) {
        print_frame("expected", want);
        print_frame("got     ", got);
    }
    assert_true(same);
}

/* Independent CRC: table-driven, built here from the polynomial. */
static uint8_t ref_crc8(const uint8_t *p, size_t n)
{
    uint8_t tab[256];
    unsigned i, b;
    uint8_t c = 0xFF;
    for (i = 0; i < 256; ++i) {
        uint8_t r = (uint8_t)i;
        for (b = 0; b < 8; ++b) {
            r = (uint8_t)((r & 0x80) ? (r << 1) ^ 0x1D : r << 1);
        }
        tab[i] = r;
    }
    for (i = 0; i < n; ++i) {
        c = tab[c ^ p[i]];
    }
    return (uint8_t)(c ^ 0xFF);
}

static void fix_crc(hc_can_frame *f)
{
    uint8_t b[10];
    size_t n = 0, i;
    b[n++] = (uint8_t)(f->id & 0xFF);
    b[n++] = (uint8_t)(f->id >> 8);
    for (i = 1; i < f->len; ++i) {
        b[n++] = f->data[i];
    }
    f->data[0] = ref_crc8(b, n);
}

static void assert_near(double want, double got, double tol)
{
    if (!(fabs(want - got) <= tol)) {
        printf("expected %.9g +- %.3g, got %.9g\n", want, tol, got);
    }
    assert_true(fabs(want - got) <= tol);
}

/* ---- CRC ---- */
static void test_crc_catalogue(void **st)
{
    (void)st;
    assert_int_equal(hc_can_crc8((const uint8_t *)"123456789", 9), 0x4B);
    assert_int_equal(hc_can_crc8(NULL, 0), 0x00); /* init 0xFF ^ xorout 0xFF */
}

static void test_crc_autosar_vectors(void **st)
{
    /* AUTOSAR SWS CRC Library, CRC8 (SAE-J1850) check values */
    static const struct { const char *hex; uint8_t crc; } v[] = {
        { "00000000", 0x59 }, { "F20183", 0x37 }, { "0FAA0055", 0x79 }, { "00FF5511", 0xB8 },
        { "332255AABBCCDDEEFF", 0xCB }, { "926B55", 0x8C }, { "FFFFFFFF", 0x74 },
    };
    size_t i;
    (void)st;
    for (i = 0; i < sizeof v / sizeof v[0]; ++i) {
        /* bytes, not a frame: the 9-byte vector does not fit one (it overflowed f.data before) */
        uint8_t b[16];
        size_t n = strlen(v[i].hex) / 2, k;
        assert_true(n <= sizeof b);
        for (k = 0; k < n; ++k) {
            char h[3] = { v[i].hex[2 * k], v[i].hex[2 * k + 1], 0 };
            b[k] = (uint8_t)strtoul(h, NULL, 16);
        }
        assert_int_equal(hc_can_crc8(b, n), v[i].crc);
        assert_int_equal(ref_crc8(b, n), v[i].crc);
    }
}

static void test_frame_crc_covers_id(void **st)
{
    hc_can_frame f = F("010#0005000000000000");
    uint8_t a, b;
    (void)st;
    a = hc_can_frame_crc(&f);
    f.id = 0x011;
    b = hc_can_frame_crc(&f);
    assert_int_not_equal(a, b);
    fix_crc(&f);
    assert_int_equal(f.data[0], b);
}

/* ---- golden frames ---- */
static void test_golden_sensor(void **st)
{
    /* seq 5; joint 1: q1 = 1.0 rad -> raw 100000 = 0x186A0 at bits 12..31:
     *   byte1 = seq 5 | (0x186A0 & 0xF) << 4 = 0x05, byte2 = (0x186A0 >> 4) & 0xFF = 0x6A,
     *   byte3 = 0x186A0 >> 12 = 0x18; q1dot = -0.5 rad/s -> -500 = 0xFE0C: bytes 0C FE;
     *   fx = 12.34 N -> 1234 = 0x04D2: bytes D2 04.
     * joint 2: q2 = -2.0944 rad -> -209440 -> 2^20 - 209440 = 839136 = 0xCCDE0:
     *   byte1 = 0x05, byte2 = 0xDE, byte3 = 0xCC; q2dot = 0.25 -> 250 = 0x00FA: FA 00;
     *   fz = -10 N -> -1000 = 0xFC18: 18 FC. */
    hc_msg_sensor_a a = { 5, { 1.0f, -2.0944f }, { 12.34f, -10.0f } };
    hc_msg_sensor_b b = { 5, { -0.5f, 0.25f } };
    hc_can_frame out[2];
    hc_can_frame w1 = F("010#19056A180CFED204"), w2 = F("011#5205DECCFA0018FC");
    hc_msg_sensor_a ra;
    hc_msg_sensor_b rb;
    (void)st;
    assert_int_equal(hc_can_pack_sensor(&a, &b, out), 2);
    assert_frame_eq(&w1, &out[0]);
    assert_frame_eq(&w2, &out[1]);
    assert_int_equal(hc_can_unpack_sensor(&w1, &w2, &ra, &rb), 0);
    assert_int_equal(ra.seq, 5);
    assert_int_equal(rb.seq, 5);
    assert_near(1.0, ra.q_rad[0], 1e-7);
    assert_near(-2.0944, ra.q_rad[1], 1e-6);
    assert_near(12.34, ra.f_n[0], 1e-5);
    assert_near(-10.0, ra.f_n[1], 1e-6);
    assert_near(-0.5, rb.qd_rad_s[0], 1e-7);
    assert_near(0.25, rb.qd_rad_s[1], 1e-7);
}

static void test_golden_torque(void **st)
{
    /* seq 3, echo 5: byte1 = 3 | 5 << 4 = 0x53; tau1 = 1.5 N m / 0.005 = 300 = 0x012C: 2C 01;
     * tau2 = -20 / 0.005 = -4000 = 0xF060: 60 F0; byte6 = mode 2 | saturated 1 << 4 = 0x12;
     * DLC 7. */
    hc_msg_torque t = { 3, 5, HC_MODE_RUNNING, 1, 0, { 1.5f, -20.0f } };
    hc_can_frame out, w = F("020#93532C0160F012");
    hc_msg_torque r;
    (void)st;
    assert_int_equal(hc_can_pack_torque(&t, &out), 7);
    assert_frame_eq(&w, &out);
    assert_int_equal(hc_can_unpack_torque(&w, &r), 0);
    assert_int_equal(r.seq, 3);
    assert_int_equal(r.echo_seq, 5);
    assert_int_equal(r.mode, HC_MODE_RUNNING);
    assert_int_equal(r.saturated, 1);
    assert_int_equal(r.fault, 0);
    assert_near(1.5, r.tau_nm[0], 1e-7);
    assert_near(-20.0, r.tau_nm[1], 1e-7);
}

static void test_golden_commands(void **st)
{
    /* CMD_MODE seq 1, ARM = 1: byte1 = 1 | 1 << 4 = 0x11, rest (and the MAC) zero. */
    hc_msg_cmd_mode cm = { 1, HC_CMD_ARM }, rcm;
    /* CMD_X_D seq 2: x_d = 2.0 m -> 200000 = 0x30D40 at 12..31: byte1 = 0x02, byte2 = 0xD4,
     * byte3 = 0x30; ramp 1.5 s / 0.1 = 15 = 0x0F at byte4. */
    hc_msg_cmd_pos cp = { 2, 2.0f, 1.5f }, rcp;
    /* CMD_FZ_D seq 7: fz_d = -10 N -> -1000 = 0xFC18 at 12..27: byte1 = 7 | 0x8 << 4 = 0x87,
     * byte2 = (0xFC18 >> 4) & 0xFF = 0xC1, byte3 = 0xFC18 >> 12 = 0x0F; ramp 2.0 s -> 20 = 0x14. */
    hc_msg_cmd_force cf = { 7, -10.0f, 2.0f }, rcf;
    hc_can_frame out, wm = F("080#6811000000000000"), wx = F("081#F502D4300F000000"),
                      wf = F("084#8B87C10F14000000");
    uint32_t id = 0;
    (void)st;
    assert_int_equal(hc_can_pack_cmd_mode(&cm, &out), 8);
    assert_frame_eq(&wm, &out);
    assert_int_equal(hc_can_pack_cmd_pos(HC_CAN_ID_CMD_X_D, &cp, &out), 8);
    assert_frame_eq(&wx, &out);
    assert_int_equal(hc_can_pack_cmd_force(HC_CAN_ID_CMD_FZ_D, &cf, &out), 8);
    assert_frame_eq(&wf, &out);
    assert_int_equal(hc_can_unpack_cmd_mode(&wm, &rcm), 0);
    assert_int_equal(rcm.seq, 1);
    assert_int_equal(rcm.cmd, HC_CMD_ARM);
    assert_int_equal(hc_can_unpack_cmd_pos(&wx, &id, &rcp), 0);
    assert_int_equal(id, HC_CAN_ID_CMD_X_D);
    assert_int_equal(rcp.seq, 2);
    assert_near(2.0, rcp.pos_m, 1e-7);
    assert_near(1.5, rcp.ramp_s, 1e-7);
    assert_int_equal(hc_can_unpack_cmd_force(&wf, &id, &rcf), 0);
    assert_int_equal(id, HC_CAN_ID_CMD_FZ_D);
    assert_int_equal(rcf.seq, 7);
    assert_near(-10.0, rcf.f_n, 1e-7);
    assert_near(2.0, rcf.ramp_s, 1e-7);
    /* a position frame is not a force command and vice versa */
    assert_int_equal(hc_can_unpack_cmd_force(&wx, &id, &rcf), -ENOMSG);
    assert_int_equal(hc_can_pack_cmd_pos(HC_CAN_ID_CMD_FZ_D, &cp, &out), -EINVAL);
}

static void test_golden_heartbeat(void **st)
{
    /* seq 9, mode ARMED: byte1 = 9 | 1 << 4 = 0x19; fault 0x2A; version 1;
     * uptime 123456789 ms = 0x075BCD15: 15 CD 5B 07. */
    hc_msg_heartbeat h = { 9, HC_MODE_ARMED, 0x2A, 1, 123456789u }, r;
    hc_can_frame out, w = F("100#81192A0115CD5B07");
    (void)st;
    assert_int_equal(hc_can_pack_heartbeat(&h, &out), 8);
    assert_frame_eq(&w, &out);
    assert_int_equal(hc_can_unpack_heartbeat(&w, &r), 0);
    assert_int_equal(r.seq, 9);
    assert_int_equal(r.mode, HC_MODE_ARMED);
    assert_int_equal(r.fault_code, 0x2A);
    assert_int_equal(r.protocol_version, 1);
    assert_int_equal(r.uptime_ms, 123456789u);
    /* 5 since CMD_FV is authenticated (4: the command MAC covers the boot epoch) */
    assert_int_equal(HC_PROTOCOL_VERSION, 5);
}

static void test_golden_security(void **st)
{
    /* seq 5, event 1 at bit 12: byte1 = 0x15; locked 0x20 (all IDs) at 13..18: bit 18 = byte2
     * 0x04; lockouts 3 at 24..31; forged 0x1234 at 32..47: 34 12; locked_out 0xBEEF at 48..63:
     * EF BE. CRC-8/SAE-J1850 over 02 01 15 04 03 34 12 EF BE (bitwise, by hand in Python) =
     * 0xDA. */
    hc_msg_security v = { 5, 1, 0x20, 3, 0x1234, 0xBEEF }, r;
    hc_can_frame out, w = F("102#DA1504033412EFBE");
    (void)st;
    assert_int_equal(hc_can_pack_security(&v, &out), 8);
    assert_frame_eq(&w, &out);
    assert_int_equal(hc_can_unpack_security(&w, &r), 0);
    assert_int_equal(r.seq, 5);
    assert_int_equal(r.event, 1);
    assert_int_equal(r.locked, 0x20);
    assert_int_equal(r.lockouts, 3);
    assert_int_equal(r.forged, 0x1234);
    assert_int_equal(r.locked_out, 0xBEEF);
    v.locked = 64;   /* only 6 domains */
    assert_int_equal(hc_can_pack_security(&v, &out), -EINVAL);
    w.data[2] |= 0x80u;   /* reserved bit 23 */
    w.data[0] = hc_can_frame_crc(&w);
    assert_int_equal(hc_can_unpack_security(&w, &r), -EILSEQ);
}

static void test_golden_cmd_fv(void **st)
{
    /* seq 3, cmd_index 2 (CMD_Z_D): byte1 = 3 | 2 << 4 = 0x23; last_fv 0x12345678 at 16..47:
     * 78 56 34 12; the MAC at 48..63 is 0 in a plain pack (the counts belong to the
     * REJECTIONS report, ignored here). CRC-8/SAE-J1850 over 01 01 23 78 56 34 12 0000
     * (bitwise, by hand in Python) = 0x82. */
    hc_msg_cmd_fv v = { 3, 2, 0x12345678u, 10, 255, 0 }, r;
    hc_can_frame out, w = F("101#8223785634120000"), bad;
    (void)st;
    assert_int_equal(hc_can_pack_cmd_fv(&v, &out), 8);
    assert_frame_eq(&w, &out);
    assert_int_equal(hc_can_unpack_cmd_fv(&w, &r), 0);
    assert_int_equal(r.seq, 3);
    assert_int_equal(r.cmd_index, 2);
    assert_int_equal(r.last_fv, 0x12345678u);
    assert_int_equal(r.forged, 0);
    assert_int_equal(r.stale, 0);
    assert_int_equal(r.mac, 0);
    {   /* a signed report: its MAC is read as it is and written back the same */
        hc_can_frame sgn = w, again;
        hc_msg_cmd_fv u;
        sgn.data[6] = 0x0a;
        sgn.data[7] = 0xff;
        sgn.data[0] = hc_can_frame_crc(&sgn);
        assert_int_equal(hc_can_unpack_cmd_fv(&sgn, &u), 0);
        assert_int_not_equal(u.mac, 0);
        assert_int_equal(hc_can_pack_cmd_fv(&u, &again), 8);
        assert_frame_eq(&sgn, &again);
    }
    v.cmd_index = 7;                       /* five command IDs, the epoch, the rejections */
    assert_int_equal(hc_can_pack_cmd_fv(&v, &out), -EINVAL);
    bad = w;
    bad.data[1] = 0x73;                    /* cmd_index 7 on the wire: out of range */
    bad.data[0] = hc_can_frame_crc(&bad);
    assert_int_equal(hc_can_unpack_cmd_fv(&bad, &r), -ERANGE);
    /* the epoch report: seq 3, cmd_index 5 (BOOT_EPOCH): byte1 = 0x53; epoch 7 at 16..47.
     * CRC-8/SAE-J1850 over 01 01 53 07 00 00 00 00 00 (bitwise, in Python) = 0x09. */
    {
        hc_msg_cmd_fv e = { 3, HC_CMD_FV_EPOCH, 7u, 0, 0, 0 };
        hc_can_frame we = F("101#0953070000000000");
        assert_int_equal(hc_can_pack_cmd_fv(&e, &out), 8);
        assert_frame_eq(&we, &out);
        assert_int_equal(hc_can_unpack_cmd_fv(&we, &r), 0);
        assert_int_equal(r.cmd_index, HC_CMD_FV_EPOCH);
        assert_int_equal(r.last_fv, 7u);
    }
    /* the rejections report: seq 4, cmd_index 6: byte1 = 0x64; forged 0x1234 at 16..31, stale
     * 0xBEEF at 32..47: 34 12 EF BE. CRC over 01 01 64 34 12 EF BE 00 00 (Python) = 0xFF. */
    {
        hc_msg_cmd_fv c = { 4, HC_CMD_FV_REJECTIONS, 99u, 0x1234, 0xBEEF, 0 };
        hc_can_frame wc = F("101#FF643412EFBE0000");
        assert_int_equal(hc_can_pack_cmd_fv(&c, &out), 8);
        assert_frame_eq(&wc, &out);
        assert_int_equal(hc_can_unpack_cmd_fv(&wc, &r), 0);
        assert_int_equal(r.cmd_index, HC_CMD_FV_REJECTIONS);
        assert_int_equal(r.last_fv, 0u);
        assert_int_equal(r.forged, 0x1234);
        assert_int_equal(r.stale, 0xBEEF);
    }
}

static void test_golden_telemetry(void **st)
{
    /* TELEM_POS seq 0: x_e = 0.001 m -> 1000 = 0x003E8 at 12..31: byte1 = 0x8 << 4 = 0x80,
     * byte2 = 0x3E, byte3 = 0x00; z_e = -0.0005 -> -500 -> 2^20 - 500 = 0xFFE0C at 32..51:
     * byte4 = 0x0C, byte5 = 0xFE, byte6 = 0x0F. DLC 7. */
    hc_msg_telem_pos tp = { 0, { 0.001f, -0.0005f } }, rtp;
    /* TELEM_FORCE seq 15: fe_x = 0.5 N -> 50 = 0x0032 at 12..27, fe_z = -1.25 -> -125 = 0xFF83
     * at 28..43, loop 250 us = 0x0FA at 44..59: byte1 = 0xF | 0x2 << 4 = 0x2F, byte2 = 0x03,
     * byte3 = 0x0 | 0x3 << 4 = 0x30, byte4 = 0xF8, byte5 = 0xF | 0xA << 4 = 0xAF,
     * byte6 = 0x0F, byte7 = 0x00. */
    hc_msg_telem_force tf = { 15, { 0.5f, -1.25f }, 250 }, rtf;
    /* TELEM_COMP seq 4: h_x = 3.0 -> 300 = 0x012C, h_z = -0.01 -> -1 = 0xFFFF:
     * byte1 = 4 | 0xC << 4 = 0xC4, byte2 = 0x12, byte3 = 0x0 | 0xF << 4 = 0xF0, byte4 = 0xFF,
     * byte5 = 0x0F. DLC 6. */
    hc_msg_telem_comp tc = { 4, { 3.0f, -0.01f } }, rtc;
    /* TELEM_COUNTERS seq 6: rx 1 at 12..27, overruns 0x1234 at 28..43, drops 0xBEEF at 44..59:
     * byte1 = 6 | 1 << 4 = 0x16, byte2 = 0x00, byte3 = 0x4 << 4 = 0x40, byte4 = 0x23,
     * byte5 = 0x1 | 0xF << 4 = 0xF1, byte6 = 0xEE, byte7 = 0x0B. */
    hc_msg_telem_counters tn = { 6, 1, 0x1234, 0xBEEF }, rtn;
    hc_can_frame out, wp = F("110#08803E000CFE0F"), wf = F("111#092F0330F8AF0F00"),
                      wc = F("112#36C412F0FF0F"), wn = F("113#E616004023F1EE0B");
    (void)st;
    assert_int_equal(hc_can_pack_telem_pos(&tp, &out), 7);
    assert_frame_eq(&wp, &out);
    assert_int_equal(hc_can_pack_telem_force(&tf, &out), 8);
    assert_frame_eq(&wf, &out);
    assert_int_equal(hc_can_pack_telem_comp(&tc, &out), 6);
    assert_frame_eq(&wc, &out);
    assert_int_equal(hc_can_pack_telem_counters(&tn, &out), 8);
    assert_frame_eq(&wn, &out);
    assert_int_equal(hc_can_unpack_telem_pos(&wp, &rtp), 0);
    assert_near(0.001, rtp.x_e_m[0], 1e-9);
    assert_near(-0.0005, rtp.x_e_m[1], 1e-9);
    assert_int_equal(hc_can_unpack_telem_force(&wf, &rtf), 0);
    assert_int_equal(rtf.seq, 15);
    assert_near(0.5, rtf.f_e_n[0], 1e-7);
    assert_near(-1.25, rtf.f_e_n[1], 1e-7);
    assert_int_equal(rtf.loop_time_us, 250);
    assert_int_equal(hc_can_unpack_telem_comp(&wc, &rtc), 0);
    assert_near(3.0, rtc.h_out_m_s2[0], 1e-7);
    assert_near(-0.01, rtc.h_out_m_s2[1], 1e-7);
    assert_int_equal(hc_can_unpack_telem_counters(&wn, &rtn), 0);
    assert_int_equal(rtn.rx_errors, 1);
    assert_int_equal(rtn.overruns, 0x1234);
    assert_int_equal(rtn.tx_drops, 0xBEEF);
}

/* ---- unpack error paths: each returns its own errno and leaves the output untouched ---- */
static void test_unpack_errors_torque(void **st)
{
    hc_can_frame good = F("020#93532C0160F012"), f;
    hc_msg_torque r, canary;
    (void)st;
    memset(&canary, 0xA5, sizeof canary);
#define EXPECT_ERR(frame, err)                                           \
    do {                                                                 \
        r = canary;                                                      \
        assert_int_equal(hc_can_unpack_torque(frame, &r), err);          \
        assert_memory_equal(&r, &canary, sizeof r);                      \
    } while (0)
    EXPECT_ERR(NULL, -EINVAL);
    assert_int_equal(hc_can_unpack_torque(&good, NULL), -EINVAL);
    f = good; f.id = 0x021;                   /* unknown ID */
    EXPECT_ERR(&f, -ENOMSG);
    f = good; f.id = HC_CAN_ID_SENSOR_1;      /* someone else's ID */
    EXPECT_ERR(&f, -ENOMSG);
    f = good; f.len = 8; fix_crc(&f);         /* wrong length, CRC right for it */
    EXPECT_ERR(&f, -EMSGSIZE);
    f = good; f.len = 6; fix_crc(&f);
    EXPECT_ERR(&f, -EMSGSIZE);
    f = good; f.data[3] ^= 0x01;              /* one payload bit flipped */
    EXPECT_ERR(&f, -EBADMSG);
    f = good; f.data[0] ^= 0x80;              /* CRC byte flipped */
    EXPECT_ERR(&f, -EBADMSG);
    f = good; f.data[6] |= 0x40; fix_crc(&f); /* reserved bit 54 */
    EXPECT_ERR(&f, -EILSEQ);
    f = good; f.data[6] = (uint8_t)((f.data[6] & 0xF0) | 4); fix_crc(&f); /* mode 4 > FAULT */
    EXPECT_ERR(&f, -ERANGE);
    f = good; f.data[2] = 0x01; f.data[3] = 0x7D; fix_crc(&f); /* tau1 raw 32001 > 32000 */
    EXPECT_ERR(&f, -ERANGE);
#undef EXPECT_ERR
}

static void test_unpack_errors_sensor(void **st)
{
    hc_can_frame w1 = F("010#19056A180CFED204"), w2 = F("011#5205DECCFA0018FC"), f;
    hc_msg_sensor_a a, ca;
    hc_msg_sensor_b b, cb;
    (void)st;
    memset(&ca, 0x5A, sizeof ca);
    memset(&cb, 0x5A, sizeof cb);
#define EXPECT_ERR(x1, x2, err)                                          \
    do {                                                                 \
        a = ca; b = cb;                                                  \
        assert_int_equal(hc_can_unpack_sensor(x1, x2, &a, &b), err);     \
        assert_memory_equal(&a, &ca, sizeof a);                          \
        assert_memory_equal(&b, &cb, sizeof b);                          \
    } while (0)
    EXPECT_ERR(NULL, &w2, -EINVAL);
    EXPECT_ERR(&w1, NULL, -EINVAL);
    EXPECT_ERR(&w2, &w1, -ENOMSG);             /* swapped */
    f = w2; f.data[1] = (uint8_t)((f.data[1] & 0xF0) | 6); fix_crc(&f);
    EXPECT_ERR(&w1, &f, -EPROTO);              /* step 5 with step 6 */
    f = w1; f.data[7] ^= 0x10;
    EXPECT_ERR(&f, &w2, -EBADMSG);
    f = w2; f.len = 7; fix_crc(&f);
    EXPECT_ERR(&w1, &f, -EMSGSIZE);
    /* q1 raw 500001 = 0x7A121 (> 500000): byte1 = 5 | 1 << 4, byte2 = 0x12, byte3 = 0x7A */
    f = w1; f.data[1] = 0x15; f.data[2] = 0x12; f.data[3] = 0x7A; fix_crc(&f);
    EXPECT_ERR(&f, &w2, -ERANGE);
    /* fz raw -32001 = 0x82FF */
    f = w2; f.data[6] = 0xFF; f.data[7] = 0x82; fix_crc(&f);
    EXPECT_ERR(&w1, &f, -ERANGE);
    assert_int_equal(hc_can_unpack_sensor(&w1, &w2, NULL, &b), -EINVAL);
#undef EXPECT_ERR
}

static void test_unpack_errors_others(void **st)
{
    hc_can_frame f;
    hc_msg_heartbeat h;
    hc_msg_cmd_mode cm;
    hc_msg_cmd_pos cp;
    hc_msg_telem_pos tp;
    hc_msg_telem_force tf;
    hc_msg_telem_comp tc;
    hc_msg_telem_counters tn;
    (void)st;
    f = F("100#81192A0115CD5B07"); f.data[2] ^= 1;
    assert_int_equal(hc_can_unpack_heartbeat(&f, &h), -EBADMSG);
    f = F("100#81192A0115CD5B07"); f.data[1] = 0x49; fix_crc(&f); /* mode 4 */
    assert_int_equal(hc_can_unpack_heartbeat(&f, &h), -ERANGE);
    f = F("080#6811000000000000"); f.data[1] = 0x41; fix_crc(&f); /* cmd 4 */
    assert_int_equal(hc_can_unpack_cmd_mode(&f, &cm), -ERANGE);
    f = F("080#6811000000000000"); f.data[3] = 0x01; fix_crc(&f); /* reserved bit 24 */
    assert_int_equal(hc_can_unpack_cmd_mode(&f, &cm), -EILSEQ);
    f = F("081#F502D4300F000000"); f.len = 7;
    assert_int_equal(hc_can_unpack_cmd_pos(&f, NULL, &cp), -EMSGSIZE);
    f = F("110#08803E000CFE0F"); f.data[6] |= 0x10; fix_crc(&f); /* reserved bit 52 */
    assert_int_equal(hc_can_unpack_telem_pos(&f, &tp), -EILSEQ);
    /* fe_x raw -32768 = 0x8000 is outside [-32767, 32767]: byte1 high nibble 0, byte2 0x00,
     * byte3 low nibble 0x8 */
    f = F("111#092F0330F8AF0F00"); f.data[1] = 0x0F; f.data[2] = 0x00; f.data[3] = 0x38;
    fix_crc(&f);
    assert_int_equal(hc_can_unpack_telem_force(&f, &tf), -ERANGE);
    f = F("112#36C412F0FF0F"); f.id = 0x113;
    assert_int_equal(hc_can_unpack_telem_comp(&f, &tc), -ENOMSG);
    assert_int_equal(hc_can_unpack_telem_counters(&f, &tn), -EMSGSIZE);
    assert_string_equal(hc_can_unpack_error_name(-EBADMSG), "CRC mismatch");
    assert_string_equal(hc_can_unpack_error_name(0), "ok");
    assert_non_null(hc_can_unpack_error_name(-12345));
}

/* ---- pack argument checks and saturation ---- */
static void test_pack_saturation(void **st)
{
    hc_msg_sensor_a a = { 0, { 7.0f, -1e9f }, { 1000.0f, -INFINITY } };
    hc_msg_sensor_b b = { 0, { 99.0f, -99.0f } };
    hc_msg_torque t = { 0, 0, HC_MODE_RUNNING, 0, 0, { 500.0f, -500.0f } }, rt;
    hc_msg_telem_pos tp = { 0, { 1.0f, -1.0f } }, rtp;
    hc_msg_cmd_pos cp = { 0, 0.0f, -3.0f }, rcp;
    hc_msg_sensor_a ra;
    hc_msg_sensor_b rb;
    hc_can_frame out[2];
    (void)st;
    assert_int_equal(hc_can_pack_sensor(&a, &b, out), 2);
    assert_int_equal(hc_can_unpack_sensor(&out[0], &out[1], &ra, &rb), 0);
    assert_near(5.0, ra.q_rad[0], 1e-6);
    assert_near(-5.0, ra.q_rad[1], 1e-6);
    assert_near(320.0, ra.f_n[0], 1e-4);
    assert_near(-320.0, ra.f_n[1], 1e-4);
    assert_near(30.0, rb.qd_rad_s[0], 1e-6);
    assert_near(-30.0, rb.qd_rad_s[1], 1e-6);
    assert_int_equal(hc_can_pack_torque(&t, &out[0]), 7);
    /* tau1 saturates at raw 32000 = 0x7D00 -> bytes 2,3 = 00 7D; tau2 at -32000 = 0x8300 */
    assert_int_equal(out[0].data[2], 0x00);
    assert_int_equal(out[0].data[3], 0x7D);
    assert_int_equal(out[0].data[4], 0x00);
    assert_int_equal(out[0].data[5], 0x83);
    assert_int_equal(hc_can_unpack_torque(&out[0], &rt), 0);
    assert_near(160.0, rt.tau_nm[0], 1e-6);
    assert_near(-160.0, rt.tau_nm[1], 1e-6);
    assert_int_equal(hc_can_pack_telem_pos(&tp, &out[0]), 7);
    assert_int_equal(hc_can_unpack_telem_pos(&out[0], &rtp), 0);
    assert_near(0.524287, rtp.x_e_m[0], 1e-7);
    assert_near(-0.524287, rtp.x_e_m[1], 1e-7);
    assert_int_equal(hc_can_pack_cmd_pos(HC_CAN_ID_CMD_Z_D, &cp, &out[0]), 8);
    assert_int_equal(hc_can_unpack_cmd_pos(&out[0], NULL, &rcp), 0);
    assert_near(0.0, rcp.ramp_s, 0.0);
}

static void test_pack_rejects(void **st)
{
    hc_msg_sensor_a a = { 3, { 0.0f, 0.0f }, { 0.0f, 0.0f } };
    hc_msg_sensor_b b = { 3, { 0.0f, 0.0f } };
    hc_msg_torque t = { 0, 0, 0, 0, 0, { 0.0f, 0.0f } };
    hc_msg_heartbeat h = { 0, 0, 0, 1, 0 };
    hc_msg_cmd_mode cm = { 0, 4 };
    hc_can_frame out[2];
    (void)st;
    b.seq = 4;
    assert_int_equal(hc_can_pack_sensor(&a, &b, out), -EINVAL); /* different steps */
    b.seq = 3;
    a.q_rad[1] = NAN;
    assert_int_equal(hc_can_pack_sensor(&a, &b, out), -EINVAL);
    a.q_rad[1] = 0.0f;
    a.seq = b.seq = 16;
    assert_int_equal(hc_can_pack_sensor(&a, &b, out), -EINVAL);
    assert_int_equal(hc_can_pack_sensor(NULL, &b, out), -EINVAL);
    t.tau_nm[0] = NAN;
    assert_int_equal(hc_can_pack_torque(&t, out), -EINVAL);
    t.tau_nm[0] = 0.0f;
    t.mode = 4;
    assert_int_equal(hc_can_pack_torque(&t, out), -EINVAL);
    t.mode = 0;
    t.echo_seq = 16;
    assert_int_equal(hc_can_pack_torque(&t, out), -EINVAL);
    h.mode = 9;
    assert_int_equal(hc_can_pack_heartbeat(&h, out), -EINVAL);
    assert_int_equal(hc_can_pack_cmd_mode(&cm, out), -EINVAL);
}

/* ---- random round trips (xorshift, fixed seed) ---- */
static uint32_t rng = 0x12345678u;
static float urand(float lo, float hi)
{
    rng ^= rng << 13;
    rng ^= rng >> 17;
    rng ^= rng << 5;
    return lo + (hi - lo) * (float)(rng >> 8) / 16777216.0f;
}

static void test_round_trips(void **st)
{
    int i, j;
    (void)st;
    for (i = 0; i < 20000; ++i) {
        hc_msg_sensor_a a, ra;
        hc_msg_sensor_b b, rb;
        hc_msg_torque t, rt;
        hc_msg_telem_pos tp, rtp;
        hc_can_frame out[2];
        a.seq = b.seq = (uint8_t)(i & 15);
        for (j = 0; j < 2; ++j) {
            a.q_rad[j] = urand(-5.0f, 5.0f);
            a.f_n[j] = urand(-320.0f, 320.0f);
            b.qd_rad_s[j] = urand(-30.0f, 30.0f);
            t.tau_nm[j] = urand(-160.0f, 160.0f);
            tp.x_e_m[j] = urand(-0.5f, 0.5f);
        }
        t.seq = (uint8_t)((i * 7) & 15);
        t.echo_seq = (uint8_t)(i & 15);
        t.mode = (uint8_t)(i & 3);
        t.saturated = (uint8_t)((i >> 2) & 1);
        t.fault = (uint8_t)((i >> 3) & 1);
        tp.seq = (uint8_t)(i & 15);
        assert_int_equal(hc_can_pack_sensor(&a, &b, out), 2);
        assert_int_equal(hc_can_unpack_sensor(&out[0], &out[1], &ra, &rb), 0);
        assert_int_equal(ra.seq, a.seq);
        for (j = 0; j < 2; ++j) {
            /* half a quantum plus float rounding of the conversion */
            assert_near(a.q_rad[j], ra.q_rad[j], 0.5e-5 + 1e-6);
            assert_near(a.f_n[j], ra.f_n[j], 0.5e-2 + 1e-4);
            assert_near(b.qd_rad_s[j], rb.qd_rad_s[j], 0.5e-3 + 1e-5);
        }
        assert_int_equal(hc_can_pack_torque(&t, &out[0]), 7);
        assert_int_equal(hc_can_unpack_torque(&out[0], &rt), 0);
        assert_int_equal(rt.seq, t.seq);
        assert_int_equal(rt.echo_seq, t.echo_seq);
        assert_int_equal(rt.mode, t.mode);
        assert_int_equal(rt.saturated, t.saturated);
        assert_int_equal(rt.fault, t.fault);
        for (j = 0; j < 2; ++j) {
            assert_near(t.tau_nm[j], rt.tau_nm[j], 0.5 * 0.005 + 2e-5);
        }
        assert_int_equal(hc_can_pack_telem_pos(&tp, &out[0]), 7);
        assert_int_equal(hc_can_unpack_telem_pos(&out[0], &rtp), 0);
        for (j = 0; j < 2; ++j) {
            assert_near(tp.x_e_m[j], rtp.x_e_m[j], 0.5e-6 + 1e-7);
        }
    }
}

static void test_round_trips_slow_messages(void **st)
{
    int i, j;
    (void)st;
    for (i = 0; i < 5000; ++i) {
        hc_msg_cmd_pos cp, rcp;
        hc_msg_cmd_force cf, rcf;
        hc_msg_cmd_mode cm, rcm;
        hc_msg_heartbeat hb, rhb;
        hc_msg_telem_force tf, rtf;
        hc_msg_telem_comp tc, rtc;
        hc_msg_telem_counters tn, rtn;
        hc_can_frame f;
        uint32_t id, want_id;
        uint8_t seq = (uint8_t)(i & 15);
        cp.seq = cf.seq = cm.seq = hb.seq = tf.seq = tc.seq = tn.seq = seq;
        cp.pos_m = urand(-5.0f, 5.0f);
        cp.ramp_s = urand(0.0f, 25.5f);
        cf.f_n = urand(-320.0f, 320.0f);
        cf.ramp_s = urand(0.0f, 25.5f);
        cm.cmd = (uint8_t)(i & 3);
        hb.mode = (uint8_t)((i >> 2) & 3);
        hb.fault_code = (uint8_t)(i * 37);
        hb.protocol_version = (uint8_t)(i * 11);
        hb.uptime_ms = (uint32_t)i * 2654435761u;
        for (j = 0; j < 2; ++j) {
            tf.f_e_n[j] = urand(-327.0f, 327.0f);
            tc.h_out_m_s2[j] = urand(-327.0f, 327.0f);
        }
        tf.loop_time_us = (uint16_t)(i * 13);
        tn.rx_errors = (uint16_t)(i * 7);
        tn.overruns = (uint16_t)(i * 5);
        tn.tx_drops = (uint16_t)(i * 3);
        want_id = (i & 1) ? HC_CAN_ID_CMD_Z_D : HC_CAN_ID_CMD_X_D;
        assert_int_equal(hc_can_pack_cmd_pos(want_id, &cp, &f), 8);
        assert_int_equal(hc_can_unpack_cmd_pos(&f, &id, &rcp), 0);
        assert_int_equal(id, want_id);
        assert_int_equal(rcp.seq, seq);
        assert_near(cp.pos_m, rcp.pos_m, 0.5e-5 + 1e-6);
        assert_near(cp.ramp_s, rcp.ramp_s, 0.05 + 1e-6);
        want_id = (i & 1) ? HC_CAN_ID_CMD_FZ_D : HC_CAN_ID_CMD_FX_D;
        assert_int_equal(hc_can_pack_cmd_force(want_id, &cf, &f), 8);
        assert_int_equal(hc_can_unpack_cmd_force(&f, &id, &rcf), 0);
        assert_int_equal(id, want_id);
        assert_near(cf.f_n, rcf.f_n, 0.005 + 1e-4);
        assert_near(cf.ramp_s, rcf.ramp_s, 0.05 + 1e-6);
        assert_int_equal(hc_can_pack_cmd_mode(&cm, &f), 8);
        assert_int_equal(hc_can_unpack_cmd_mode(&f, &rcm), 0);
        assert_int_equal(rcm.cmd, cm.cmd);
        assert_int_equal(hc_can_pack_heartbeat(&hb, &f), 8);
        assert_int_equal(hc_can_unpack_heartbeat(&f, &rhb), 0);
        assert_int_equal(rhb.seq, hb.seq);
        assert_int_equal(rhb.mode, hb.mode);
        assert_int_equal(rhb.fault_code, hb.fault_code);
        assert_int_equal(rhb.protocol_version, hb.protocol_version);
        assert_int_equal(rhb.uptime_ms, hb.uptime_ms);
        assert_int_equal(hc_can_pack_telem_force(&tf, &f), 8);
        assert_int_equal(hc_can_unpack_telem_force(&f, &rtf), 0);
        assert_int_equal(rtf.loop_time_us, tf.loop_time_us);
        assert_int_equal(hc_can_pack_telem_comp(&tc, &f), 6);
        assert_int_equal(hc_can_unpack_telem_comp(&f, &rtc), 0);
        for (j = 0; j < 2; ++j) {
            assert_near(tf.f_e_n[j], rtf.f_e_n[j], 0.005 + 1e-4);
            assert_near(tc.h_out_m_s2[j], rtc.h_out_m_s2[j], 0.005 + 1e-4);
        }
        assert_int_equal(hc_can_pack_telem_counters(&tn, &f), 8);
        assert_int_equal(hc_can_unpack_telem_counters(&f, &rtn), 0);
        assert_int_equal(rtn.seq, tn.seq);
        assert_int_equal(rtn.rx_errors, tn.rx_errors);
        assert_int_equal(rtn.overruns, tn.overruns);
        assert_int_equal(rtn.tx_drops, tn.tx_drops);
    }
}

/* ---- the E2E checker ---- */
static void test_e2e_counts(void **st)
{
    hc_can_e2e_rx rx;
    hc_msg_torque t = { 0, 0, HC_MODE_ARMED, 0, 0, { 0.0f, 0.0f } };
    hc_can_frame f;
    const hc_can_e2e_counts *c;
    (void)st;
    hc_can_e2e_init(&rx);
    t.seq = 14;
    hc_can_pack_torque(&t, &f);
    assert_int_equal(hc_can_e2e_check(&rx, &f), 0);   /* first frame: accepted */
    t.seq = 15;
    hc_can_pack_torque(&t, &f);
    assert_int_equal(hc_can_e2e_check(&rx, &f), 0);   /* 14 -> 15 */
    assert_int_equal(hc_can_e2e_check(&rx, &f), -EALREADY); /* repeat */
    t.seq = 2;
    hc_can_pack_torque(&t, &f);
    assert_int_equal(hc_can_e2e_check(&rx, &f), 2);   /* 15 -> 2 wraps, lost 0 and 1 */
    f.data[4] ^= 0x01;
    assert_int_equal(hc_can_e2e_check(&rx, &f), -EBADMSG);
    f.data[4] ^= 0x01;
    f.len = 8;
    assert_int_equal(hc_can_e2e_check(&rx, &f), -EMSGSIZE);
    f.len = 7;
    f.id = 0x7FF;
    assert_int_equal(hc_can_e2e_check(&rx, &f), -ENOMSG);
    f.id = HC_CAN_ID_TORQUE;
    f.data[6] = 0x05; fix_crc(&f);                      /* mode 5 */
    assert_int_equal(hc_can_e2e_check(&rx, &f), -ERANGE);
    f.data[6] = 0x81; fix_crc(&f);                      /* reserved bit 55 */
    assert_int_equal(hc_can_e2e_check(&rx, &f), -EILSEQ);
    t.seq = 3;
    hc_can_pack_torque(&t, &f);
    assert_int_equal(hc_can_e2e_check(&rx, &f), 0);
    c = hc_can_e2e_counts_of(&rx, HC_CAN_ID_TORQUE);
    assert_non_null(c);
    assert_int_equal(c->ok, 4);
    assert_int_equal(c->repeats, 1);
    assert_int_equal(c->gaps, 1);
    assert_int_equal(c->lost, 2);
    assert_int_equal(c->crc_errors, 1);
    assert_int_equal(c->len_errors, 1);
    assert_int_equal(c->range_errors, 1);
    assert_int_equal(c->reserved_errors, 1);
    assert_int_equal(rx.unknown_id, 1);
    assert_int_equal(hc_can_e2e_total_errors(&rx), 6);
    assert_null(hc_can_e2e_counts_of(&rx, 0x7FF));
    /* per ID: a different message's counter is independent */
    c = hc_can_e2e_counts_of(&rx, HC_CAN_ID_HEARTBEAT);
    assert_int_equal(c->ok, 0);
}

/* The counter window (MaxDeltaCounter 7): a frame 1..7 steps behind the last accepted one is
 * stale and refused without moving the window; 7 lost is the largest accepted gap. */
static void test_e2e_stale_window(void **st)
{
    hc_can_e2e_rx rx;
    hc_msg_torque t = { 0, 0, HC_MODE_ARMED, 0, 0, { 0.0f, 0.0f } };
    hc_can_frame f;
    const hc_can_e2e_counts *c;
    unsigned back;
    (void)st;
    hc_can_e2e_init(&rx);
    t.seq = 10;
    hc_can_pack_torque(&t, &f);
    assert_int_equal(hc_can_e2e_check(&rx, &f), 0);
    for (back = 1; back <= 7; ++back) {          /* 9, 8, ..., 3: all behind 10 */
        t.seq = (uint8_t)((10u - back) & 15u);
        hc_can_pack_torque(&t, &f);
        assert_int_equal(hc_can_e2e_check(&rx, &f), -ESTALE);
    }
    t.seq = 11;                                  /* the window did not move: 10 -> 11 */
    hc_can_pack_torque(&t, &f);
    assert_int_equal(hc_can_e2e_check(&rx, &f), 0);
    t.seq = (uint8_t)((11u + 8u) & 15u);         /* 7 lost: accepted */
    hc_can_pack_torque(&t, &f);
    assert_int_equal(hc_can_e2e_check(&rx, &f), 7);
    t.seq = 12;                                  /* 9 ahead of 3 (8 lost) = 7 behind: stale */
    hc_can_pack_torque(&t, &f);
    assert_int_equal(hc_can_e2e_check(&rx, &f), -ESTALE);
    c = hc_can_e2e_counts_of(&rx, HC_CAN_ID_TORQUE);
    assert_int_equal(c->stale, 8);
    assert_int_equal(c->ok, 3);
    assert_int_equal(c->lost, 7);
    assert_int_equal(hc_can_e2e_total_errors(&rx), 8);
}

static void test_sensor_pairing(void **st)
{
    hc_can_frame w1 = F("010#19056A180CFED204"), w2 = F("011#5205DECCFA0018FC"), f;
    hc_can_sensor_rx rx;
    hc_msg_sensor_a a;
    hc_msg_sensor_b b;
    (void)st;
    hc_can_sensor_rx_init(&rx);
    assert_int_equal(hc_can_sensor_rx_push(&rx, &w2, &a, &b), 0); /* either order */
    assert_int_equal(hc_can_sensor_rx_push(&rx, &w1, &a, &b), 1);
    assert_int_equal(a.seq, 5);
    assert_near(1.0, a.q_rad[0], 1e-7);
    assert_near(-10.0, a.f_n[1], 1e-6);
    assert_near(0.25, b.qd_rad_s[1], 1e-7);
    assert_int_equal(hc_can_sensor_rx_push(&rx, &w2, &a, &b), 0);  /* pair consumed */
    f = w1; /* SENSOR_1 of step 6 does not pair with SENSOR_2 of step 5 */
    f.data[1] = (uint8_t)((f.data[1] & 0xF0) | 6);
    fix_crc(&f);
    assert_int_equal(hc_can_sensor_rx_push(&rx, &f, &a, &b), 0);
    assert_int_equal(a.seq, 5);
    f = w2; /* its own SENSOR_2 does */
    f.data[1] = (uint8_t)((f.data[1] & 0xF0) | 6);
    fix_crc(&f);
    assert_int_equal(hc_can_sensor_rx_push(&rx, &f, &a, &b), 1);
    assert_int_equal(a.seq, 6);
    assert_int_equal(b.seq, 6);
    assert_int_equal(hc_can_sensor_rx_push(&rx, &w1, &a, &b), 0);
    f = w2;
    f.data[7] ^= 1; /* a corrupted partner is reported, not applied */
    assert_int_equal(hc_can_sensor_rx_push(&rx, &f, &a, &b), -EBADMSG);
    assert_int_equal(a.seq, 6);
    f = F("020#93532C0160F012");
    assert_int_equal(hc_can_sensor_rx_push(&rx, &f, &a, &b), -ENOMSG);
}

/* ---- the table itself: properties every entry must have ---- */
static void test_table_invariants(void **st)
{
    size_t i, j;
    uint32_t prev = 0;
    (void)st;
    for (i = 0; i < HC_CAN_N_MESSAGES; ++i) {
        const hc_can_message *m = hc_can_message_at(i);
        uint64_t seen = 0;
        assert_non_null(m);
        assert_true(m->id <= 0x7FF);
        assert_true(i == 0 || m->id > prev); /* sorted, unique */
        prev = m->id;
        assert_true(m->dlc >= 2 && m->dlc <= 8);
        assert_true(m->n_signals >= 3);
        assert_int_equal(m->signals[0].kind, HC_SIG_CRC);
        assert_int_equal(m->signals[0].start_bit, 0);
        assert_int_equal(m->signals[1].kind, HC_SIG_COUNTER);
        assert_int_equal(m->signals[1].start_bit, 8);
        assert_int_equal(m->signals[1].bit_len, 4);
        for (j = 0; j < m->n_signals; ++j) {
            const hc_can_signal *s = &m->signals[j];
            uint64_t w = (((uint64_t)1 << s->bit_len) - 1u) << s->start_bit;
            assert_true(s->start_bit + s->bit_len <= 8u * m->dlc);
            assert_int_equal(seen & w, 0); /* no overlap */
            seen |= w;
            assert_true(s->scale_den > 0 && s->scale_num != 0);
            assert_true(s->raw_min <= s->raw_max);
            if (s->is_signed) {
                assert_true(s->raw_min >= -((int64_t)1 << (s->bit_len - 1)));
                assert_true(s->raw_max < ((int64_t)1 << (s->bit_len - 1)));
            } else {
                assert_true(s->raw_min >= 0);
                assert_true(s->raw_max < ((int64_t)1 << s->bit_len));
            }
        }
        assert_int_equal(seen, hc_can_used_bits(m));
    }
    assert_null(hc_can_message_at(HC_CAN_N_MESSAGES));
    assert_null(hc_can_find(0x7FF, NULL));
    /* fast loop at the lowest IDs */
    assert_int_equal(hc_can_message_at(0)->id, HC_CAN_ID_SENSOR_1);
    assert_int_equal(hc_can_message_at(2)->id, HC_CAN_ID_TORQUE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_crc_catalogue),
        cmocka_unit_test(test_crc_autosar_vectors),
        cmocka_unit_test(test_frame_crc_covers_id),
        cmocka_unit_test(test_golden_sensor),
        cmocka_unit_test(test_golden_torque),
        cmocka_unit_test(test_golden_commands),
        cmocka_unit_test(test_golden_heartbeat),
        cmocka_unit_test(test_golden_cmd_fv),
        cmocka_unit_test(test_golden_security),
        cmocka_unit_test(test_golden_telemetry),
        cmocka_unit_test(test_unpack_errors_torque),
        cmocka_unit_test(test_unpack_errors_sensor),
        cmocka_unit_test(test_unpack_errors_others),
        cmocka_unit_test(test_pack_saturation),
        cmocka_unit_test(test_pack_rejects),
        cmocka_unit_test(test_round_trips),
        cmocka_unit_test(test_round_trips_slow_messages),
        cmocka_unit_test(test_e2e_counts),
        cmocka_unit_test(test_e2e_stale_window),
        cmocka_unit_test(test_sensor_pairing),
        cmocka_unit_test(test_table_invariants),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
