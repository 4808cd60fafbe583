/* hc_can_fast.c: the specialised pack/unpack of the fast-loop messages (SENSOR_1, SENSOR_2,
 * TORQUE), which run every control step on the MCU. Same contract and the same results, bit for
 * bit and error for error, as the table-driven reference in hc_can_msgs.c
 * (hc_can_*_table(), declared in hc_can_table.h); tests/can/test_fast.c and the fuzzer
 * (tests/can/fuzz_unpack.c) compare the two. What makes them cheap:
 *  - 32-bit integers only: each signal is assembled from its bytes with constant shifts, the
 *    range check is one unsigned compare on the raw field, no 64-bit helpers, no table walk;
 *  - the CRC uses the 256-byte table (hc_can_crc8_table), and the register after the two ID
 *    bytes is a compile-time constant per ID (HC_CRC8_AFTER_ID);
 *  - float32 only, no double: physical = (float)raw / den and raw = round(phys * den) exactly
 *    as hc_can_signal_to_phys()/_to_raw() compute them for scale_num = 1, offset 0 (the
 *    multiplication by 1 and the addition of 0 there are exact), with roundf() replaced by an
 *    exact integer rounding (round_half_away()) that needs no libm call.
 * Bit positions below are those of the table (hc_can_table.c); the scales and limits are the
 * HC_CAN_*_DEN / _LIM macros the table itself is written with.
 *
 * Layouts (bit i of the payload = bit i % 8 of byte i / 8):
 *   SENSOR_1/2: crc 0|8, seq 8|4, q 12|20 s, qdot 32|16 s, f 48|16 s            (8 bytes)
 *   TORQUE:     crc 0|8, seq 8|4, echo_seq 12|4, tau1 16|16 s, tau2 32|16 s,
 *               mode 48|4, saturated 52|1, fault 53|1, bits 54..55 reserved     (7 bytes)
 */
#include "hc_can_msgs.h"

#include <errno.h>
#include <math.h>

#include "hc_can_e2e.h"
#include "hc_can_table.h"

#define T hc_can_crc8_table

/* CRC register after bytes 1..7 (sensor) or 1..6 (torque), from the constant ID prefix. */
static inline unsigned crc_sensor(unsigned crc, const uint8_t d[8])
{
    crc = T[crc ^ d[1]];
    crc = T[crc ^ d[2]];
    crc = T[crc ^ d[3]];
    crc = T[crc ^ d[4]];
    crc = T[crc ^ d[5]];
    crc = T[crc ^ d[6]];
    return T[crc ^ d[7]]; /* the CRC is this ^ 0xFF (xorout) */
}

static inline unsigned crc_torque(const uint8_t d[8])
{
    unsigned crc = HC_CRC8_AFTER_ID(HC_CAN_ID_TORQUE);
    crc = T[crc ^ d[1]];
    crc = T[crc ^ d[2]];
    crc = T[crc ^ d[3]];
    crc = T[crc ^ d[4]];
    crc = T[crc ^ d[5]];
    return T[crc ^ d[6]]; /* the CRC is this ^ 0xFF (xorout) */
}

/* Sign-extend the low n bits of u (portable: no right shift of a negative value). */
#define SEXT(u, n) ((int32_t)((u) ^ (1u << ((n) - 1))) - (int32_t)(1u << ((n) - 1)))
/* Raw field u of n bits, two's complement, in [-lim, lim] <=> ((u + lim) mod 2^n) <= 2 lim.
 * OUT_OF_RANGE is 2 lim - that, which has its top bit set exactly when u is out of range, so
 * several fields are checked with one test of (a | b | c) & 0x80000000. */
#define OUT_OF_RANGE(u, n, lim) \
    (2u * (uint32_t)(lim) - (((u) + (uint32_t)(lim)) & ((1u << (n)) - 1u)))
#define SIGN_BIT 0x80000000u

/* hc_can_signal_to_raw() for scale 1/den, offset 0, range [-lim, lim]: x = phys * den, then
 * roundf(x) (half away from zero) saturated to [-lim, lim]. Returns 0, or -1 for NaN (which the
 * reference rejects before it packs anything; the test for it sits on the saturating path, so
 * in-range values pay nothing for it). The rounding is done in integers, exactly: 2x = x + x is
 * exact, t = trunc(2x), and for x >= 0 roundf(x) = floor(x + 1/2) = floor((floor(2x) + 1) / 2)
 * = (t + 1) / 2; for x < 0 by symmetry (t - 1) / 2, with C's division truncating toward zero.
 * |2x| < 2 lim < 2^31. */
static inline int raw_of(float phys, float den, int32_t lim, int32_t *raw)
{
    float x = phys * den;
    if (fabsf(x) < (float)lim) { /* -lim < x < lim; false for NaN */
        int32_t t = (int32_t)(x + x);
        *raw = (t + (t < 0 ? -1 : 1)) / 2;
        return 0;
    }
    if (x >= (float)lim) {
        *raw = lim;
        return 0;
    }
    *raw = -lim; /* x <= -lim, or NaN (as hc_can_signal_to_raw()) */
    return x <= (float)-lim ? 0 : -1;
}

/* Validate one sensor frame (ID, length, CRC, ranges; all 64 bits are used, so no reserved bits)
 * and extract its raw fields. Same checks in the same order as hc_can_validate(). */
static inline int sensor_frame(const hc_can_frame *f, uint32_t id, unsigned crc0, int32_t raw[3])
{
    const uint8_t *d;
    uint32_t uq, uqd, uf;
    if (!f) {
        return -EINVAL;
    }
    if (f->id != id) {
        return -ENOMSG;
    }
    if (f->len != HC_CAN_LEN_SENSOR) {
        return -EMSGSIZE;
    }
    d = f->data;
    if ((crc_sensor(crc0, d) ^ d[0]) != 0xFFu) {
        return -EBADMSG;
    }
    uq = ((uint32_t)d[1] >> 4) | ((uint32_t)d[2] << 4) | ((uint32_t)d[3] << 12);
    uqd = (uint32_t)d[4] | ((uint32_t)d[5] << 8);
    uf = (uint32_t)d[6] | ((uint32_t)d[7] << 8);
    if ((OUT_OF_RANGE(uq, 20, HC_CAN_Q_LIM) | OUT_OF_RANGE(uqd, 16, HC_CAN_QD_LIM) |
         OUT_OF_RANGE(uf, 16, HC_CAN_F_LIM)) & SIGN_BIT) {
        return -ERANGE;
    }
    raw[0] = SEXT(uq, 20);
    raw[1] = SEXT(uqd, 16);
    raw[2] = SEXT(uf, 16);
    return 0;
}

int hc_can_unpack_sensor(const hc_can_frame *f1, const hc_can_frame *f2, hc_msg_sensor_a *a,
                         hc_msg_sensor_b *b)
{
    int32_t r1[3], r2[3];
    int err;
    if (!a || !b) {
        return -EINVAL;
    }
    err = sensor_frame(f1, HC_CAN_ID_SENSOR_1, HC_CRC8_AFTER_ID(HC_CAN_ID_SENSOR_1), r1);
    if (err) {
        return err;
    }
    err = sensor_frame(f2, HC_CAN_ID_SENSOR_2, HC_CRC8_AFTER_ID(HC_CAN_ID_SENSOR_2), r2);
    if (err) {
        return err;
    }
    if (((f1->data[1] ^ f2->data[1]) & 0x0Fu) != 0u) {
        return -EPROTO;
    }
    a->seq = b->seq = (uint8_t)(f1->data[1] & 0x0Fu);
    a->q_rad[0] = (float)r1[0] / (float)HC_CAN_Q_DEN;
    a->q_rad[1] = (float)r2[0] / (float)HC_CAN_Q_DEN;
    b->qd_rad_s[0] = (float)r1[1] / (float)HC_CAN_QD_DEN;
    b->qd_rad_s[1] = (float)r2[1] / (float)HC_CAN_QD_DEN;
    a->f_n[0] = (float)r1[2] / (float)HC_CAN_F_DEN;
    a->f_n[1] = (float)r2[2] / (float)HC_CAN_F_DEN;
    return 0;
}

/* The raw fields of one sensor frame, or -1 when a value is NaN. */
static inline int sensor_raws(float q, float qd, float fn, int32_t raw[3])
{
    return raw_of(q, (float)HC_CAN_Q_DEN, HC_CAN_Q_LIM, &raw[0]) |
           raw_of(qd, (float)HC_CAN_QD_DEN, HC_CAN_QD_LIM, &raw[1]) |
           raw_of(fn, (float)HC_CAN_F_DEN, HC_CAN_F_LIM, &raw[2]);
}

static inline void sensor_put(hc_can_frame *out, uint32_t id, unsigned crc0, unsigned seq,
                              const int32_t raw[3])
{
    uint32_t uq = (uint32_t)raw[0], uqd = (uint32_t)raw[1], uf = (uint32_t)raw[2];
    uint8_t *d = out->data;
    out->id = id;
    out->len = HC_CAN_LEN_SENSOR;
    d[1] = (uint8_t)(seq | ((uq & 0x0Fu) << 4));
    d[2] = (uint8_t)(uq >> 4);
    d[3] = (uint8_t)(uq >> 12);
    d[4] = (uint8_t)uqd;
    d[5] = (uint8_t)(uqd >> 8);
    d[6] = (uint8_t)uf;
    d[7] = (uint8_t)(uf >> 8);
    d[0] = (uint8_t)(crc_sensor(crc0, d) ^ 0xFFu);
}

int hc_can_pack_sensor(const hc_msg_sensor_a *a, const hc_msg_sensor_b *b, hc_can_frame out[2])
{
    int32_t r1[3], r2[3];
    if (!a || !b || !out || a->seq > 15u || a->seq != b->seq ||
        (sensor_raws(a->q_rad[0], b->qd_rad_s[0], a->f_n[0], r1) |
         sensor_raws(a->q_rad[1], b->qd_rad_s[1], a->f_n[1], r2)) != 0) {
        return -EINVAL;
    }
    sensor_put(&out[0], HC_CAN_ID_SENSOR_1, HC_CRC8_AFTER_ID(HC_CAN_ID_SENSOR_1), a->seq, r1);
    sensor_put(&out[1], HC_CAN_ID_SENSOR_2, HC_CRC8_AFTER_ID(HC_CAN_ID_SENSOR_2), a->seq, r2);
    return 2;
}

int hc_can_pack_torque(const hc_msg_torque *t, hc_can_frame *out)
{
    int32_t r1, r2;
    uint32_t u1, u2;
    uint8_t *d;
    if (!t || !out || t->seq > 15u || t->echo_seq > 15u || t->mode > HC_MODE_FAULT ||
        (raw_of(t->tau_nm[0], (float)HC_CAN_TAU_DEN, HC_CAN_TAU_LIM, &r1) |
         raw_of(t->tau_nm[1], (float)HC_CAN_TAU_DEN, HC_CAN_TAU_LIM, &r2)) != 0) {
        return -EINVAL;
    }
    u1 = (uint32_t)r1;
    u2 = (uint32_t)r2;
    d = out->data;
    out->id = HC_CAN_ID_TORQUE;
    out->len = HC_CAN_LEN_TORQUE;
    d[1] = (uint8_t)(t->seq | (t->echo_seq << 4));
    d[2] = (uint8_t)u1;
    d[3] = (uint8_t)(u1 >> 8);
    d[4] = (uint8_t)u2;
    d[5] = (uint8_t)(u2 >> 8);
    d[6] = (uint8_t)(t->mode | (t->saturated ? 0x10u : 0u) | (t->fault ? 0x20u : 0u));
    d[7] = 0u;
    d[0] = (uint8_t)(crc_torque(d) ^ 0xFFu);
    return HC_CAN_LEN_TORQUE;
}

/* Validate a torque frame (ID already known to be TORQUE) and give its raw tau fields. */
static inline int torque_frame(const hc_can_frame *f, uint32_t *u1, uint32_t *u2)
{
    const uint8_t *d = f->data;
    if (f->len != HC_CAN_LEN_TORQUE) {
        return -EMSGSIZE;
    }
    if ((crc_torque(d) ^ d[0]) != 0xFFu) {
        return -EBADMSG;
    }
    if (d[6] & 0xC0u) { /* bits 54..55; byte 7 lies beyond the DLC and is not looked at */
        return -EILSEQ;
    }
    *u1 = (uint32_t)d[2] | ((uint32_t)d[3] << 8);
    *u2 = (uint32_t)d[4] | ((uint32_t)d[5] << 8);
    if (((OUT_OF_RANGE(*u1, 16, HC_CAN_TAU_LIM) | OUT_OF_RANGE(*u2, 16, HC_CAN_TAU_LIM)) &
         SIGN_BIT) ||
        (d[6] & 0x0Fu) > HC_MODE_FAULT) {
        return -ERANGE;
    }
    return 0;
}

int hc_can_unpack_torque(const hc_can_frame *f, hc_msg_torque *out)
{
    uint32_t u1, u2;
    int err;
    if (!out || !f) {
        return -EINVAL;
    }
    if (f->id != HC_CAN_ID_TORQUE) {
        return -ENOMSG;
    }
    err = torque_frame(f, &u1, &u2);
    if (err) {
        return err;
    }
    out->seq = (uint8_t)(f->data[1] & 0x0Fu);
    out->echo_seq = (uint8_t)(f->data[1] >> 4);
    out->tau_nm[0] = (float)SEXT(u1, 16) / (float)HC_CAN_TAU_DEN;
    out->tau_nm[1] = (float)SEXT(u2, 16) / (float)HC_CAN_TAU_DEN;
    out->mode = (uint8_t)(f->data[6] & 0x0Fu);
    out->saturated = (uint8_t)((f->data[6] >> 4) & 1u);
    out->fault = (uint8_t)((f->data[6] >> 5) & 1u);
    return 0;
}

int hc_can_validate_fast(const hc_can_frame *f)
{
    int32_t raw[3];
    uint32_t u1, u2;
    switch (f->id) {
    case HC_CAN_ID_SENSOR_1:
        return sensor_frame(f, HC_CAN_ID_SENSOR_1, HC_CRC8_AFTER_ID(HC_CAN_ID_SENSOR_1), raw);
    case HC_CAN_ID_SENSOR_2:
        return sensor_frame(f, HC_CAN_ID_SENSOR_2, HC_CRC8_AFTER_ID(HC_CAN_ID_SENSOR_2), raw);
    case HC_CAN_ID_TORQUE:
        return torque_frame(f, &u1, &u2);
    default:
        return 1;
    }
}
