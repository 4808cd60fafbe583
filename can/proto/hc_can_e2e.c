/* hc_can_e2e.c: CRC-8/SAE-J1850, frame validation against the table, and the receive-side E2E
 * checker (counter gaps and repeats), AUTOSAR E2E profile 1 style. */
#include "hc_can_e2e.h"

#include <errno.h>
#include <string.h>

/* Bitwise, MSB first: poly x^8 + x^4 + x^3 + x^2 + 1 (0x1D), init 0xFF, xorout 0xFF. Eight
 * shifts per byte is ~70 cycles/byte on a Cortex-M4: 8 bytes per frame, 3 frames per step. */
uint8_t hc_can_crc8(const uint8_t *bytes, size_t n)
{
    uint8_t crc = 0xFFu;
    size_t i;
    for (i = 0; i < n; ++i) {
        int b;
        crc ^= bytes[i];
        for (b = 0; b < 8; ++b) {
            crc = (uint8_t)((crc & 0x80u) ? (((unsigned)crc << 1) ^ 0x1Du) : ((unsigned)crc << 1));
        }
    }
    return (uint8_t)(crc ^ 0xFFu);
}

uint8_t hc_can_frame_crc(const hc_can_frame *f)
{
    uint8_t buf[2 + 7];
    size_t n = 0, i;
    buf[n++] = (uint8_t)(f->id & 0xFFu);
    buf[n++] = (uint8_t)((f->id >> 8) & 0xFFu);
    for (i = 1; i < f->len && i < 8u; ++i) {
        buf[n++] = f->data[i];
    }
    return hc_can_crc8(buf, n);
}

int hc_can_validate(const hc_can_frame *f, const hc_can_message **msg_out)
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
    err = hc_can_validate(f, NULL);
    switch (err) {
    case 0: break;
    case -EMSGSIZE: c->len_errors++; return err;
    case -EBADMSG: c->crc_errors++; return err;
    case -EILSEQ: c->reserved_errors++; return err;
    case -ERANGE: c->range_errors++; return err;
    default: return err;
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
