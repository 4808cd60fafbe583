/* hc_can_e2e.c: CRC-8/SAE-J1850, frame validation against the table, and the receive-side E2E
 * checker (counter gaps and repeats), AUTOSAR E2E profile 1 style. */
#include "hc_can_e2e.h"

#include <errno.h>
#include <string.h>

/* CRC-8/SAE-J1850 (poly 0x1D, init 0xFF, xorout 0xFF), one table look-up per byte (the table
 * is described in hc_can_e2e.h). The bitwise form it replaces took eight shift/xor steps per
 * byte; see can/README.md for the measured instruction counts. */
#define E4(i) HC_CRC8_ENTRY(i), HC_CRC8_ENTRY((i) + 1u), HC_CRC8_ENTRY((i) + 2u), HC_CRC8_ENTRY((i) + 3u)
#define E16(i) E4(i), E4((i) + 4u), E4((i) + 8u), E4((i) + 12u)
#define E64(i) E16(i), E16((i) + 16u), E16((i) + 32u), E16((i) + 48u)
const uint8_t hc_can_crc8_table[256] = { E64(0u), E64(64u), E64(128u), E64(192u) };
#undef E4
#undef E16
#undef E64

uint8_t hc_can_crc8(const uint8_t *bytes, size_t n)
{
    unsigned crc = 0xFFu;
    size_t i;
    for (i = 0; i < n; ++i) {
        crc = hc_can_crc8_table[crc ^ bytes[i]];
    }
    return (uint8_t)(crc ^ 0xFFu);
}

uint8_t hc_can_frame_crc(const hc_can_frame *f)
{
    unsigned crc = hc_can_crc8_table[0xFFu ^ (f->id & 0xFFu)];
    size_t i;
    crc = hc_can_crc8_table[crc ^ ((f->id >> 8) & 0xFFu)];
    for (i = 1; i < f->len && i < 8u; ++i) {
        crc = hc_can_crc8_table[crc ^ f->data[i]];
    }
    return (uint8_t)(crc ^ 0xFFu);
}

/* The fast-loop IDs take the specialised checks (hc_can_fast.c), every other ID the table walk;
 * tests/can/test_fast.c checks the two agree. Table indices: SENSOR_1 0, SENSOR_2 1, TORQUE 2. */
int hc_can_validate(const hc_can_frame *f, const hc_can_message **msg_out)
{
    int err;
    if (!f) {
        return -EINVAL;
    }
    err = hc_can_validate_fast(f);
    if (err == 1) {
        return hc_can_validate_table(f, msg_out);
    }
    if (err == 0 && msg_out) {
        *msg_out = hc_can_message_at(f->id == HC_CAN_ID_SENSOR_1   ? 0u
                                     : f->id == HC_CAN_ID_SENSOR_2 ? 1u
                                                                   : 2u);
    }
    return err;
}

int hc_can_validate_table(const hc_can_frame *f, const hc_can_message **msg_out)
{
    const hc_can_message *m;
    uint64_t payload = 0, used;
    size_t i;
    if (!f) {
        return -EINVAL;
    }
    m = hc_can_find(f->id, NULL);
    if (!m) {
        return -ENOMSG;
    }
    if (f->len != m->dlc) {
        return -EMSGSIZE;
    }
    if (f->data[0] != hc_can_frame_crc(f)) {
        return -EBADMSG;
    }
    for (i = 0; i < f->len; ++i) {
        payload |= (uint64_t)f->data[i] << (8u * i);
    }
    used = hc_can_used_bits(m);
    if (payload & ~used) {
        return -EILSEQ;
    }
    for (i = 0; i < m->n_signals; ++i) {
        const hc_can_signal *s = &m->signals[i];
        int64_t raw;
        if (s->kind != HC_SIG_DATA) {
            continue;
        }
        raw = hc_can_signal_get_raw(s, f->data);
        if (raw < s->raw_min || raw > s->raw_max) {
            return -ERANGE;
        }
    }
    if (msg_out) {
        *msg_out = m;
    }
    return 0;
}

void hc_can_e2e_init(hc_can_e2e_rx *rx)
{
    memset(rx, 0, sizeof *rx);
}

static int validate_counted(hc_can_e2e_counts *c, const hc_can_frame *f)
{
    const int err = hc_can_validate(f, NULL);
    switch (err) {
    case 0: break;
    case -EMSGSIZE: c->len_errors++; break;
    case -EBADMSG: c->crc_errors++; break;
    case -EILSEQ: c->reserved_errors++; break;
    case -ERANGE: c->range_errors++; break;
    default: break;
    }
    return err;
}

int hc_can_e2e_check_data(hc_can_e2e_rx *rx, const hc_can_frame *f)
{
    size_t idx;
    int err;
    if (!rx || !f) {
        return -EINVAL;
    }
    if (!hc_can_find(f->id, &idx)) {
        rx->unknown_id++;
        return -ENOMSG;
    }
    err = validate_counted(&rx->msg[idx], f);
    if (err < 0) {
        return err;
    }
    rx->msg[idx].ok++;
    return 0;
}

int hc_can_e2e_check(hc_can_e2e_rx *rx, const hc_can_frame *f)
{
    size_t idx;
    hc_can_e2e_counts *c;
    int err;
    unsigned seq, d;
    if (!rx || !f) {
        return -EINVAL;
    }
    if (!hc_can_find(f->id, &idx)) {
        rx->unknown_id++;
        return -ENOMSG;
    }
    c = &rx->msg[idx];
    err = validate_counted(c, f);
    if (err < 0) {
        return err;
    }
    seq = f->data[1] & 0x0Fu;
    d = 0;
    if (rx->have_last[idx]) {
        d = (seq - rx->last_seq[idx] - 1u) & 0x0Fu;
        if (d == 15u) {
            c->repeats++;
            return -EALREADY;
        }
    }
    rx->have_last[idx] = 1;
    rx->last_seq[idx] = (uint8_t)seq;
    c->ok++;
    if (d) {
        c->gaps++;
        c->lost += d;
    }
    return (int)d;
}

const hc_can_e2e_counts *hc_can_e2e_counts_of(const hc_can_e2e_rx *rx, uint32_t id)
{
    size_t idx;
    if (!rx || !hc_can_find(id, &idx)) {
        return NULL;
    }
    return &rx->msg[idx];
}

uint32_t hc_can_e2e_total_errors(const hc_can_e2e_rx *rx)
{
    uint32_t t = rx->unknown_id;
    size_t i;
    for (i = 0; i < HC_CAN_N_MESSAGES; ++i) {
        const hc_can_e2e_counts *c = &rx->msg[i];
        t += c->crc_errors + c->len_errors + c->reserved_errors + c->range_errors + c->repeats;
    }
    return t;
}
