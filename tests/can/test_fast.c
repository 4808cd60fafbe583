/* test_fast.c: the specialised pack/unpack of the fast-loop messages (can/proto/hc_can_fast.c)
 * against the table-driven reference (hc_can_*_table(), hc_can_msgs.c), and the CRC-8 table
 * against the bitwise definition. The reference walks the message table, so agreement on every
 * case below means the specialised code has the table's layout, scales, ranges, rounding,
 * saturation and error order. Cases: random in-range and out-of-range values, the rounding ties
 * (k + 1/2) / den and their float neighbours, the range limits and their neighbours, +-0, +-inf,
 * NaN, subnormals; random and mutated frames (one bit flipped, CRC fixed or not, wrong ID and
 * length, reserved bits). Outputs are pre-filled with a canary so "writes nothing on error" is
 * compared too. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hc_can_e2e.h"
#include "hc_can_msgs.h"
#include "hc_can_table.h"

static uint32_t rng_state = 0x2545F491u;
static uint32_t rnd(void) /* xorshift32 */
{
    uint32_t x = rng_state;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    return rng_state = x;
}

/* Bitwise CRC-8/SAE-J1850 register step, the definition (poly 0x1D, MSB first). */
static uint8_t bitwise_table_entry(unsigned b)
{
    unsigned r = b, k;
    for (k = 0; k < 8; ++k) {
        r = (r & 0x80u) ? ((r << 1) ^ 0x1Du) & 0xFFu : (r << 1) & 0xFFu;
    }
    return (uint8_t)r;
}

static uint8_t bitwise_crc8(const uint8_t *p, size_t n)
{
    unsigned c = 0xFFu;
    size_t i;
    for (i = 0; i < n; ++i) {
        c = bitwise_table_entry(c ^ p[i]);
    }
    return (uint8_t)(c ^ 0xFFu);
}

static void test_crc_table(void **st)
{
    unsigned i, n;
    (void)st;
    for (i = 0; i < 256; ++i) {
        if (hc_can_crc8_table[i] != bitwise_table_entry(i)) {
            fail_msg("crc8 table[%u]: expected 0x%02X, got 0x%02X", i, bitwise_table_entry(i),
                     hc_can_crc8_table[i]);
        }
    }
    assert_int_equal(hc_can_crc8((const uint8_t *)"123456789", 9), 0x4B);
    for (n = 0; n < 2000; ++n) {
        uint8_t buf[16];
        size_t len = rnd() % 17u, k;
        for (k = 0; k < len; ++k) {
            buf[k] = (uint8_t)rnd();
        }
        assert_int_equal(hc_can_crc8(buf, len), bitwise_crc8(buf, len));
    }
    {
        const uint32_t ids[] = { HC_CAN_ID_SENSOR_1, HC_CAN_ID_SENSOR_2, HC_CAN_ID_TORQUE, 0x7FFu };
        for (i = 0; i < 4; ++i) {
            uint8_t idb[2];
            unsigned want;
            idb[0] = (uint8_t)(ids[i] & 0xFFu);
            idb[1] = (uint8_t)(ids[i] >> 8);
            want = bitwise_table_entry(bitwise_table_entry(0xFFu ^ idb[0]) ^ idb[1]);
            assert_int_equal(HC_CRC8_AFTER_ID(ids[i]), want);
        }
    }
}

/* The layout the specialised code is written for, read from the table. */
static void expect_sig(uint32_t id, const char *name, unsigned start, unsigned len, int is_signed,
                       int32_t den, int64_t lim)
{
    const hc_can_message *m = hc_can_find(id, NULL);
    const hc_can_signal *s = hc_can_signal_find(m, name);
    assert_non_null(s);
    if (s->start_bit != start || s->bit_len != len || s->is_signed != is_signed ||
        s->scale_num != 1 || s->scale_den != den || s->offset_num != 0 || s->raw_min != -lim ||
        s->raw_max != lim) {
        fail_msg("0x%03X %s: expected %u|%u signed %d 1/%d [%lld, %lld], got %u|%u signed %u "
                 "%d/%d+%d [%lld, %lld]", (unsigned)id, name, start, len, is_signed, (int)den,
                 (long long)-lim, (long long)lim, s->start_bit, s->bit_len, s->is_signed,
                 (int)s->scale_num, (int)s->scale_den, (int)s->offset_num,
                 (long long)s->raw_min, (long long)s->raw_max);
    }
}

static void test_layout_matches_table(void **st)
{
    unsigned j;
    (void)st;
    for (j = 0; j < 2; ++j) {
        uint32_t id = j ? HC_CAN_ID_SENSOR_2 : HC_CAN_ID_SENSOR_1;
        const hc_can_message *m = hc_can_find(id, NULL);
        assert_int_equal(m->dlc, 8);
        assert_int_equal(m->n_signals, 5);
        assert_true(hc_can_used_bits(m) == ~(uint64_t)0);
        expect_sig(id, j ? "q2" : "q1", 12, 20, 1, HC_CAN_Q_DEN, HC_CAN_Q_LIM);
        expect_sig(id, j ? "q2dot" : "q1dot", 32, 16, 1, HC_CAN_QD_DEN, HC_CAN_QD_LIM);
        expect_sig(id, j ? "fz" : "fx", 48, 16, 1, HC_CAN_F_DEN, HC_CAN_F_LIM);
    }
    {
        const hc_can_message *m = hc_can_find(HC_CAN_ID_TORQUE, NULL);
        assert_int_equal(m->dlc, 7);
        assert_int_equal(m->n_signals, 8);
        assert_true(hc_can_used_bits(m) == (((uint64_t)1 << 54) - 1u));
        expect_sig(HC_CAN_ID_TORQUE, "tau1", 16, 16, 1, HC_CAN_TAU_DEN, HC_CAN_TAU_LIM);
        expect_sig(HC_CAN_ID_TORQUE, "tau2", 32, 16, 1, HC_CAN_TAU_DEN, HC_CAN_TAU_LIM);
    }
}

/* ---- value generator: random, edges, ties ------------------------------------------------- */
static float interesting(float den, float lim_raw)
{
    float lim = lim_raw / den;
    uint32_t r = rnd();
    float k, v;
    switch (r % 12u) {
    case 0: return ((float)(int32_t)(rnd() % 2000001u) - 1000000.0f) / 1000000.0f * lim;
    case 1: return ((float)(int32_t)(rnd() % 2000001u) - 1000000.0f) / 1000000.0f * 1.3f * lim;
    case 2: /* a tie (k + 1/2) / den in float, and its neighbours */
        k = (float)(int32_t)(rnd() % (uint32_t)(2.0f * lim_raw + 3.0f)) - lim_raw - 1.0f;
        v = (k + 0.5f) / den;
        return (rnd() & 1u) ? v : nextafterf(v, (rnd() & 1u) ? INFINITY : -INFINITY);
    case 3: /* x * den lands exactly on a tie: (k + 1/2) is exact in float for |k| < 2^22 */
        k = (float)(int32_t)(rnd() % 2001u) - 1000.0f;
        return (k + 0.5f) / den;
    case 4: /* the limits and their neighbours */
        v = (rnd() & 1u) ? lim : -lim;
        switch (rnd() % 3u) {
        case 0: return v;
        case 1: return nextafterf(v, INFINITY);
        default: return nextafterf(v, -INFINITY);
        }
    case 5: /* just inside/outside the saturation threshold in raw units */
        v = ((rnd() & 1u) ? 1.0f : -1.0f) * (lim_raw + ((float)(rnd() % 5u) - 2.0f) * 0.5f) / den;
        return v;
    case 6: return (rnd() & 1u) ? 0.0f : -0.0f;
    case 7: return (rnd() & 1u) ? INFINITY : -INFINITY;
    case 8: { /* any bit pattern but NaN */
        uint32_t b = rnd();
        memcpy(&v, &b, sizeof v);
        return isnan(v) ? 1.0f : v;
    }
    case 9: return ((rnd() & 1u) ? 1.0f : -1.0f) * 1e-40f; /* subnormal */
    case 10: return ((float)(int32_t)(rnd() % 1001u) - 500.0f) / den; /* exact raw steps */
    default: return (rnd() % 64u == 0u) ? NAN : (float)(int32_t)(rnd() % 200u) * 0.25f - 25.0f;
    }
}

static void fill(void *p, size_t n)
{
    memset(p, 0xA5, n);
}

static void expect_frame_eq(const char *what, unsigned iter, const hc_can_frame *want,
                            const hc_can_frame *got)
{
    if (want->id != got->id || want->len != got->len ||
        memcmp(want->data, got->data, sizeof want->data) != 0) {
        char w[40], g[40];
        unsigned i;
        for (i = 0; i < 8; ++i) {
            snprintf(w + 2 * i, 3, "%02X", want->data[i]);
            snprintf(g + 2 * i, 3, "%02X", got->data[i]);
        }
        fail_msg("%s #%u: expected %03X/%u#%s, got %03X/%u#%s", what, iter, (unsigned)want->id,
                 want->len, w, (unsigned)got->id, got->len, g);
    }
}

static void expect_bits_eq(const char *what, unsigned iter, float want, float got)
{
    uint32_t a, b;
    memcpy(&a, &want, sizeof a);
    memcpy(&b, &got, sizeof b);
    if (a != b) {
        fail_msg("%s #%u: expected %.9g (0x%08X), got %.9g (0x%08X)", what, iter, (double)want,
                 (unsigned)a, (double)got, (unsigned)b);
    }
}

#define N_CASES 100000u

static void test_pack_sensor_same(void **st)
{
    unsigned it, j;
    (void)st;
    for (it = 0; it < N_CASES; ++it) {
        hc_msg_sensor_a a;
        hc_msg_sensor_b b;
        hc_can_frame want[2], got[2];
        int rw, rg;
        a.seq = (uint8_t)(rnd() % 18u);
        b.seq = (rnd() % 16u == 0u) ? (uint8_t)(rnd() % 18u) : a.seq;
        for (j = 0; j < 2; ++j) {
            a.q_rad[j] = interesting((float)HC_CAN_Q_DEN, (float)HC_CAN_Q_LIM);
            a.f_n[j] = interesting((float)HC_CAN_F_DEN, (float)HC_CAN_F_LIM);
            b.qd_rad_s[j] = interesting((float)HC_CAN_QD_DEN, (float)HC_CAN_QD_LIM);
        }
        fill(want, sizeof want);
        fill(got, sizeof got);
        rw = hc_can_pack_sensor_table(&a, &b, want);
        rg = hc_can_pack_sensor(&a, &b, got);
        if (rw != rg) {
            fail_msg("pack_sensor #%u: expected rc %d, got %d (q %.9g %.9g)", it, rw, rg,
                     (double)a.q_rad[0], (double)a.q_rad[1]);
        }
        expect_frame_eq("pack_sensor[0]", it, &want[0], &got[0]);
        expect_frame_eq("pack_sensor[1]", it, &want[1], &got[1]);
    }
}

static void test_pack_torque_same(void **st)
{
    unsigned it;
    (void)st;
    for (it = 0; it < N_CASES; ++it) {
        hc_msg_torque t;
        hc_can_frame want, got;
        int rw, rg;
        t.seq = (uint8_t)(rnd() % 18u);
        t.echo_seq = (uint8_t)(rnd() % 18u);
        t.mode = (uint8_t)(rnd() % 5u);
        t.saturated = (uint8_t)(rnd() % 3u);
        t.fault = (uint8_t)((rnd() & 1u) ? rnd() : 0u);
        t.tau_nm[0] = interesting((float)HC_CAN_TAU_DEN, (float)HC_CAN_TAU_LIM);
        t.tau_nm[1] = interesting((float)HC_CAN_TAU_DEN, (float)HC_CAN_TAU_LIM);
        fill(&want, sizeof want);
        fill(&got, sizeof got);
        rw = hc_can_pack_torque_table(&t, &want);
        rg = hc_can_pack_torque(&t, &got);
        if (rw != rg) {
            fail_msg("pack_torque #%u: expected rc %d, got %d (tau %.9g %.9g)", it, rw, rg,
                     (double)t.tau_nm[0], (double)t.tau_nm[1]);
        }
        expect_frame_eq("pack_torque", it, &want, &got);
    }
}

/* Frames to unpack: packed from random values, then maybe mutated. */
static void random_frame(hc_can_frame *f, uint32_t id)
{
    unsigned k;
    uint32_t r = rnd() % 8u;
    if (r == 0u) { /* noise */
        f->id = id;
        f->len = (uint8_t)(8u - (rnd() % 4u == 0u ? rnd() % 9u : (id == HC_CAN_ID_TORQUE)));
        for (k = 0; k < 8; ++k) {
            f->data[k] = (uint8_t)rnd();
        }
    } else if (id == HC_CAN_ID_TORQUE) {
        hc_msg_torque t;
        t.seq = (uint8_t)(rnd() % 16u);
        t.echo_seq = (uint8_t)(rnd() % 16u);
        t.mode = (uint8_t)(rnd() % 4u);
        t.saturated = (uint8_t)(rnd() & 1u);
        t.fault = (uint8_t)(rnd() & 1u);
        t.tau_nm[0] = interesting((float)HC_CAN_TAU_DEN, (float)HC_CAN_TAU_LIM);
        t.tau_nm[1] = interesting((float)HC_CAN_TAU_DEN, (float)HC_CAN_TAU_LIM);
        if (isnan(t.tau_nm[0]) || isnan(t.tau_nm[1])) {
            t.tau_nm[0] = t.tau_nm[1] = 1.0f;
        }
        assert_int_equal(hc_can_pack_torque_table(&t, f), 7);
    } else {
        hc_msg_sensor_a a;
        hc_msg_sensor_b b;
        hc_can_frame two[2];
        unsigned j;
        a.seq = b.seq = (uint8_t)(rnd() % 16u);
        for (j = 0; j < 2; ++j) {
            a.q_rad[j] = interesting((float)HC_CAN_Q_DEN, (float)HC_CAN_Q_LIM);
            a.f_n[j] = interesting((float)HC_CAN_F_DEN, (float)HC_CAN_F_LIM);
            b.qd_rad_s[j] = interesting((float)HC_CAN_QD_DEN, (float)HC_CAN_QD_LIM);
            if (isnan(a.q_rad[j]) || isnan(a.f_n[j]) || isnan(b.qd_rad_s[j])) {
                a.q_rad[j] = a.f_n[j] = b.qd_rad_s[j] = 0.5f;
            }
        }
        assert_int_equal(hc_can_pack_sensor_table(&a, &b, two), 2);
        *f = two[id == HC_CAN_ID_SENSOR_2];
    }
    if (r >= 4u) { /* flip one bit (of the payload, the length or the ID) */
        uint32_t w = rnd() % 80u;
        if (w < 64u) {
            f->data[w / 8u] ^= (uint8_t)(1u << (w % 8u));
        } else if (w < 72u) {
            f->id ^= 1u << (w - 64u);
        } else {
            f->len = (uint8_t)(rnd() % 9u);
        }
        if (r >= 5u) { /* ... and make the CRC right for it, so later checks are reached */
            f->data[0] = hc_can_frame_crc(f);
        }
    }
}

static void test_unpack_sensor_same(void **st)
{
    unsigned it;
    (void)st;
    for (it = 0; it < N_CASES; ++it) {
        hc_can_frame f1, f2;
        hc_msg_sensor_a aw, ag;
        hc_msg_sensor_b bw, bg;
        int rw, rg, j;
        random_frame(&f1, HC_CAN_ID_SENSOR_1);
        random_frame(&f2, HC_CAN_ID_SENSOR_2);
        if (rnd() % 4u != 0u) { /* mostly the same step */
            f2.data[1] = (uint8_t)((f2.data[1] & 0xF0u) | (f1.data[1] & 0x0Fu));
            f2.data[0] = hc_can_frame_crc(&f2);
        }
        if (rnd() % 32u == 0u) {
            hc_can_frame t = f1;
            f1 = f2;
            f2 = t;
        }
        fill(&aw, sizeof aw);
        fill(&ag, sizeof ag);
        fill(&bw, sizeof bw);
        fill(&bg, sizeof bg);
        rw = hc_can_unpack_sensor_table(&f1, &f2, &aw, &bw);
        rg = hc_can_unpack_sensor(&f1, &f2, &ag, &bg);
        if (rw != rg) {
            fail_msg("unpack_sensor #%u: expected rc %d (%s), got %d (%s)", it, rw,
                     hc_can_unpack_error_name(rw), rg, hc_can_unpack_error_name(rg));
        }
        assert_int_equal(aw.seq, ag.seq);
        assert_int_equal(bw.seq, bg.seq);
        for (j = 0; j < 2; ++j) {
            expect_bits_eq("q", it, aw.q_rad[j], ag.q_rad[j]);
            expect_bits_eq("f", it, aw.f_n[j], ag.f_n[j]);
            expect_bits_eq("qd", it, bw.qd_rad_s[j], bg.qd_rad_s[j]);
        }
    }
}

static void test_unpack_torque_same(void **st)
{
    unsigned it;
    (void)st;
    for (it = 0; it < N_CASES; ++it) {
        hc_can_frame f;
        hc_msg_torque w, g;
        int rw, rg;
        random_frame(&f, HC_CAN_ID_TORQUE);
        if (rnd() % 8u == 0u) { /* reserved bits 54..55 and a mode out of range */
            f.data[6] = (uint8_t)rnd();
            f.data[0] = hc_can_frame_crc(&f);
        }
        fill(&w, sizeof w);
        fill(&g, sizeof g);
        rw = hc_can_unpack_torque_table(&f, &w);
        rg = hc_can_unpack_torque(&f, &g);
        if (rw != rg) {
            fail_msg("unpack_torque #%u: expected rc %d (%s), got %d (%s)", it, rw,
                     hc_can_unpack_error_name(rw), rg, hc_can_unpack_error_name(rg));
        }
        assert_int_equal(w.seq, g.seq);
        assert_int_equal(w.echo_seq, g.echo_seq);
        assert_int_equal(w.mode, g.mode);
        assert_int_equal(w.saturated, g.saturated);
        assert_int_equal(w.fault, g.fault);
        expect_bits_eq("tau1", it, w.tau_nm[0], g.tau_nm[0]);
        expect_bits_eq("tau2", it, w.tau_nm[1], g.tau_nm[1]);
    }
}

/* Every raw value of each 16-bit signal and a sweep of the 20-bit one, unpacked both ways. */
static void test_unpack_every_raw(void **st)
{
    uint32_t u;
    (void)st;
    for (u = 0; u < (1u << 20); u += (u < 0x10000u ? 1u : 7u)) {
        hc_can_frame f1, f2, ft;
        hc_msg_sensor_a aw, ag;
        hc_msg_sensor_b bw, bg;
        hc_msg_torque tw, tg;
        f1.id = HC_CAN_ID_SENSOR_1;
        f1.len = 8;
        f1.data[1] = (uint8_t)(3u | ((u & 0xFu) << 4));
        f1.data[2] = (uint8_t)(u >> 4);
        f1.data[3] = (uint8_t)(u >> 12);
        f1.data[4] = (uint8_t)u;
        f1.data[5] = (uint8_t)(u >> 8);
        f1.data[6] = (uint8_t)(u >> 3);
        f1.data[7] = (uint8_t)(u >> 11);
        f1.data[0] = hc_can_frame_crc(&f1);
        f2 = f1;
        f2.id = HC_CAN_ID_SENSOR_2;
        f2.data[6] = (uint8_t)u;
        f2.data[7] = (uint8_t)(u >> 8);
        f2.data[0] = hc_can_frame_crc(&f2);
        fill(&aw, sizeof aw);
        fill(&ag, sizeof ag);
        fill(&bw, sizeof bw);
        fill(&bg, sizeof bg);
        assert_int_equal(hc_can_unpack_sensor_table(&f1, &f2, &aw, &bw),
                         hc_can_unpack_sensor(&f1, &f2, &ag, &bg));
        assert_memory_equal(&aw, &ag, sizeof aw);
        assert_memory_equal(&bw, &bg, sizeof bw);
        ft.id = HC_CAN_ID_TORQUE;
        ft.len = 7;
        ft.data[1] = (uint8_t)u;
        ft.data[2] = (uint8_t)u;
        ft.data[3] = (uint8_t)(u >> 8);
        ft.data[4] = (uint8_t)(u >> 4);
        ft.data[5] = (uint8_t)(u >> 12);
        ft.data[6] = (uint8_t)(u >> 16);
        ft.data[7] = (uint8_t)(u >> 5);
        ft.data[0] = hc_can_frame_crc(&ft);
        fill(&tw, sizeof tw);
        fill(&tg, sizeof tg);
        assert_int_equal(hc_can_unpack_torque_table(&ft, &tw), hc_can_unpack_torque(&ft, &tg));
        assert_memory_equal(&tw, &tg, sizeof tw);
    }
}

/* hc_can_validate() (specialised for the fast-loop IDs) against the table walk, every ID. */
static void test_validate_same(void **st)
{
    unsigned it;
    (void)st;
    assert_int_equal(hc_can_message_at(0)->id, HC_CAN_ID_SENSOR_1);
    assert_int_equal(hc_can_message_at(1)->id, HC_CAN_ID_SENSOR_2);
    assert_int_equal(hc_can_message_at(2)->id, HC_CAN_ID_TORQUE);
    for (it = 0; it < N_CASES; ++it) {
        hc_can_frame f;
        const hc_can_message *mw = NULL, *mg = NULL;
        int rw, rg;
        uint32_t pick = rnd() % 8u;
        if (pick < 3u) {
            random_frame(&f, pick == 0u ? HC_CAN_ID_SENSOR_1
                             : pick == 1u ? HC_CAN_ID_SENSOR_2 : HC_CAN_ID_TORQUE);
        } else { /* any table ID or none, random payload, mostly with a right CRC */
            const hc_can_message *m = hc_can_message_at(rnd() % (HC_CAN_N_MESSAGES + 1u));
            unsigned k;
            f.id = m ? m->id : (rnd() & 0x7FFu);
            f.len = m && rnd() % 4u ? m->dlc : (uint8_t)(rnd() % 9u);
            for (k = 0; k < 8; ++k) {
                f.data[k] = (uint8_t)((rnd() % 3u) ? 0u : rnd());
            }
            if (rnd() % 4u) {
                f.data[0] = hc_can_frame_crc(&f);
            }
        }
        rw = hc_can_validate_table(&f, &mw);
        rg = hc_can_validate(&f, &mg);
        if (rw != rg || mw != mg) {
            fail_msg("validate #%u id 0x%03X: expected rc %d (%s) msg %p, got %d (%s) msg %p", it,
                     (unsigned)f.id, rw, hc_can_unpack_error_name(rw), (const void *)mw, rg,
                     hc_can_unpack_error_name(rg), (const void *)mg);
        }
    }
    assert_int_equal(hc_can_validate(NULL, NULL), -EINVAL);
}

static void test_null_args_same(void **st)
{
    hc_can_frame f[2];
    hc_msg_sensor_a a;
    hc_msg_sensor_b b;
    hc_msg_torque t;
    (void)st;
    memset(f, 0, sizeof f);
    memset(&a, 0, sizeof a);
    memset(&b, 0, sizeof b);
    memset(&t, 0, sizeof t);
    assert_int_equal(hc_can_pack_sensor_table(&a, &b, f), hc_can_pack_sensor(&a, &b, f));
    assert_int_equal(hc_can_pack_sensor(NULL, &b, f), -EINVAL);
    assert_int_equal(hc_can_pack_sensor(&a, NULL, f), -EINVAL);
    assert_int_equal(hc_can_pack_sensor(&a, &b, NULL), -EINVAL);
    assert_int_equal(hc_can_pack_torque(NULL, f), -EINVAL);
    assert_int_equal(hc_can_pack_torque(&t, NULL), -EINVAL);
    assert_int_equal(hc_can_unpack_sensor(NULL, &f[1], &a, &b),
                     hc_can_unpack_sensor_table(NULL, &f[1], &a, &b));
    assert_int_equal(hc_can_unpack_sensor(&f[0], NULL, &a, &b),
                     hc_can_unpack_sensor_table(&f[0], NULL, &a, &b));
    assert_int_equal(hc_can_unpack_sensor(&f[0], &f[1], NULL, &b), -EINVAL);
    assert_int_equal(hc_can_unpack_sensor(&f[0], &f[1], &a, NULL), -EINVAL);
    assert_int_equal(hc_can_unpack_torque(NULL, &t), -EINVAL);
    assert_int_equal(hc_can_unpack_torque(&f[0], NULL), -EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_crc_table),
        cmocka_unit_test(test_layout_matches_table),
        cmocka_unit_test(test_pack_sensor_same),
        cmocka_unit_test(test_pack_torque_same),
        cmocka_unit_test(test_unpack_sensor_same),
        cmocka_unit_test(test_unpack_torque_same),
        cmocka_unit_test(test_unpack_every_raw),
        cmocka_unit_test(test_validate_same),
        cmocka_unit_test(test_null_args_same),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
