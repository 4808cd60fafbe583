/* hc_can_msgs.c: typed pack/unpack of every message, driven by the table (hc_can_table.c):
 * the bit positions and scales come only from there. Pack validates all arguments before it
 * writes; unpack validates the whole frame (hc_can_validate_table) before it writes anything.
 * The fast-loop messages (SENSOR_1/2, TORQUE) are here as hc_can_*_table(), the reference for
 * their specialised public versions in hc_can_fast.c. */
#include "hc_can_msgs.h"

#include <errno.h>
#include <math.h>
#include <string.h>

#include "hc_can_e2e.h"
#include "hc_can_table.h"

/* Signal indices within each message's table entry (0 = crc, 1 = seq everywhere). */
enum { S_SEQ = 1, S_2 = 2, S_3 = 3, S_4 = 4, S_5 = 5, S_6 = 6, S_7 = 7 };

static const hc_can_message *msg_of(uint32_t id)
{
    return hc_can_find(id, NULL);
}

static void frame_begin(hc_can_frame *out, const hc_can_message *m, uint8_t seq)
{
    memset(out, 0, sizeof *out);
    out->id = m->id;
    out->len = m->dlc;
    hc_can_signal_put_raw(&m->signals[S_SEQ], out->data, seq);
}

static void put_phys(const hc_can_message *m, int sig, hc_can_frame *out, float v)
{
    const hc_can_signal *s = &m->signals[sig];
    hc_can_signal_put_raw(s, out->data, hc_can_signal_to_raw(s, v));
}

static void put_raw(const hc_can_message *m, int sig, hc_can_frame *out, int64_t raw)
{
    hc_can_signal_put_raw(&m->signals[sig], out->data, raw);
}

static int64_t sat_raw(const hc_can_message *m, int sig, int64_t raw)
{
    const hc_can_signal *s = &m->signals[sig];
    return raw < s->raw_min ? s->raw_min : (raw > s->raw_max ? s->raw_max : raw);
}

static int frame_end(hc_can_frame *out)
{
    out->data[0] = hc_can_frame_crc(out);
    return out->len;
}

static float get_phys(const hc_can_message *m, int sig, const hc_can_frame *f)
{
    const hc_can_signal *s = &m->signals[sig];
    return hc_can_signal_to_phys(s, hc_can_signal_get_raw(s, f->data));
}

static int64_t get_raw(const hc_can_message *m, int sig, const hc_can_frame *f)
{
    return hc_can_signal_get_raw(&m->signals[sig], f->data);
}

static uint8_t get_seq(const hc_can_frame *f)
{
    return (uint8_t)(f->data[1] & 0x0Fu);
}

/* Validate f as message id; returns 0 and the table entry, or the unpack error. */
static int check(const hc_can_frame *f, uint32_t id, const hc_can_message **m)
{
    if (!f) {
        return -EINVAL;
    }
    if (f->id != id) {
        return -ENOMSG;
    }
    return hc_can_validate_table(f, m); /* the reference path: the table walk for every ID */
}

int hc_can_pack_sensor_table(const hc_msg_sensor_a *a, const hc_msg_sensor_b *b,
                             hc_can_frame out[2])
{
    const hc_can_message *m1 = msg_of(HC_CAN_ID_SENSOR_1), *m2 = msg_of(HC_CAN_ID_SENSOR_2);
    int j;
    if (!a || !b || !out || a->seq > 15u || a->seq != b->seq) {
        return -EINVAL;
    }
    for (j = 0; j < 2; ++j) {
        if (isnan(a->q_rad[j]) || isnan(a->f_n[j]) || isnan(b->qd_rad_s[j])) {
            return -EINVAL;
        }
    }
    for (j = 0; j < 2; ++j) {
        const hc_can_message *m = j == 0 ? m1 : m2;
        frame_begin(&out[j], m, a->seq);
        put_phys(m, S_2, &out[j], a->q_rad[j]);
        put_phys(m, S_3, &out[j], b->qd_rad_s[j]);
        put_phys(m, S_4, &out[j], a->f_n[j]);
        frame_end(&out[j]);
    }
    return 2;
}

int hc_can_unpack_sensor_table(const hc_can_frame *f1, const hc_can_frame *f2,
                               hc_msg_sensor_a *a, hc_msg_sensor_b *b)
{
    const hc_can_message *m1, *m2;
    int err;
    if (!a || !b) {
        return -EINVAL;
    }
    err = check(f1, HC_CAN_ID_SENSOR_1, &m1);
    if (err) {
        return err;
    }
    err = check(f2, HC_CAN_ID_SENSOR_2, &m2);
    if (err) {
        return err;
    }
    if (get_seq(f1) != get_seq(f2)) {
        return -EPROTO;
    }
    a->seq = b->seq = get_seq(f1);
    a->q_rad[0] = get_phys(m1, S_2, f1);
    a->q_rad[1] = get_phys(m2, S_2, f2);
    b->qd_rad_s[0] = get_phys(m1, S_3, f1);
    b->qd_rad_s[1] = get_phys(m2, S_3, f2);
    a->f_n[0] = get_phys(m1, S_4, f1);
    a->f_n[1] = get_phys(m2, S_4, f2);
    return 0;
}

int hc_can_pack_torque_table(const hc_msg_torque *t, hc_can_frame *out)
{
    const hc_can_message *m = msg_of(HC_CAN_ID_TORQUE);
    if (!t || !out || t->seq > 15u || t->echo_seq > 15u || t->mode > HC_MODE_FAULT ||
        isnan(t->tau_nm[0]) || isnan(t->tau_nm[1])) {
        return -EINVAL;
    }
    frame_begin(out, m, t->seq);
    put_raw(m, S_2, out, t->echo_seq);
    put_phys(m, S_3, out, t->tau_nm[0]);
    put_phys(m, S_4, out, t->tau_nm[1]);
    put_raw(m, S_5, out, t->mode);
    put_raw(m, S_6, out, t->saturated ? 1 : 0);
    put_raw(m, S_7, out, t->fault ? 1 : 0);
    return frame_end(out);
}

int hc_can_unpack_torque_table(const hc_can_frame *f, hc_msg_torque *out)
{
    const hc_can_message *m;
    int err = out ? check(f, HC_CAN_ID_TORQUE, &m) : -EINVAL;
    if (err) {
        return err;
    }
    out->seq = get_seq(f);
    out->echo_seq = (uint8_t)get_raw(m, S_2, f);
    out->tau_nm[0] = get_phys(m, S_3, f);
    out->tau_nm[1] = get_phys(m, S_4, f);
    out->mode = (uint8_t)get_raw(m, S_5, f);
    out->saturated = (uint8_t)get_raw(m, S_6, f);
    out->fault = (uint8_t)get_raw(m, S_7, f);
    return 0;
}

int hc_can_pack_cmd_mode(const hc_msg_cmd_mode *c, hc_can_frame *out)
{
    const hc_can_message *m = msg_of(HC_CAN_ID_CMD_MODE);
    if (!c || !out || c->seq > 15u || c->cmd > HC_CMD_CLEAR_FAULT) {
        return -EINVAL;
    }
    frame_begin(out, m, c->seq);
    put_raw(m, S_2, out, c->cmd);
    return frame_end(out);
}

int hc_can_unpack_cmd_mode(const hc_can_frame *f, hc_msg_cmd_mode *out)
{
    const hc_can_message *m;
    int err = out ? check(f, HC_CAN_ID_CMD_MODE, &m) : -EINVAL;
    if (err) {
        return err;
    }
    out->seq = get_seq(f);
    out->cmd = (uint8_t)get_raw(m, S_2, f);
    return 0;
}

static int pack_setpoint(uint32_t id, uint32_t id_a, uint32_t id_b, uint8_t seq, float v,
                         float ramp_s, hc_can_frame *out)
{
    const hc_can_message *m;
    if (!out || (id != id_a && id != id_b) || seq > 15u || isnan(v) || isnan(ramp_s)) {
        return -EINVAL;
    }
    m = msg_of(id);
    frame_begin(out, m, seq);
    put_phys(m, S_2, out, v);
    put_phys(m, S_3, out, ramp_s);
    return frame_end(out);
}

static int unpack_setpoint(const hc_can_frame *f, uint32_t id_a, uint32_t id_b, uint32_t *id_out,
                           uint8_t *seq, float *v, float *ramp_s)
{
    const hc_can_message *m;
    int err;
    if (!f) {
        return -EINVAL;
    }
    err = check(f, f->id == id_b ? id_b : id_a, &m);
    if (err) {
        return err;
    }
    if (id_out) {
        *id_out = f->id;
    }
    *seq = get_seq(f);
    *v = get_phys(m, S_2, f);
    *ramp_s = get_phys(m, S_3, f);
    return 0;
}

int hc_can_pack_cmd_pos(uint32_t id, const hc_msg_cmd_pos *c, hc_can_frame *out)
{
    if (!c) {
        return -EINVAL;
    }
    return pack_setpoint(id, HC_CAN_ID_CMD_X_D, HC_CAN_ID_CMD_Z_D, c->seq, c->pos_m, c->ramp_s,
                         out);
}

int hc_can_unpack_cmd_pos(const hc_can_frame *f, uint32_t *id_out, hc_msg_cmd_pos *out)
{
    if (!out) {
        return -EINVAL;
    }
    return unpack_setpoint(f, HC_CAN_ID_CMD_X_D, HC_CAN_ID_CMD_Z_D, id_out, &out->seq,
                           &out->pos_m, &out->ramp_s);
}

int hc_can_pack_cmd_force(uint32_t id, const hc_msg_cmd_force *c, hc_can_frame *out)
{
    if (!c) {
        return -EINVAL;
    }
    return pack_setpoint(id, HC_CAN_ID_CMD_FX_D, HC_CAN_ID_CMD_FZ_D, c->seq, c->f_n, c->ramp_s,
                         out);
}

int hc_can_unpack_cmd_force(const hc_can_frame *f, uint32_t *id_out, hc_msg_cmd_force *out)
{
    if (!out) {
        return -EINVAL;
    }
    return unpack_setpoint(f, HC_CAN_ID_CMD_FX_D, HC_CAN_ID_CMD_FZ_D, id_out, &out->seq,
                           &out->f_n, &out->ramp_s);
}

int hc_can_pack_heartbeat(const hc_msg_heartbeat *h, hc_can_frame *out)
{
    const hc_can_message *m = msg_of(HC_CAN_ID_HEARTBEAT);
    if (!h || !out || h->seq > 15u || h->mode > HC_MODE_FAULT) {
        return -EINVAL;
    }
    frame_begin(out, m, h->seq);
    put_raw(m, S_2, out, h->mode);
    put_raw(m, S_3, out, h->fault_code);
    put_raw(m, S_4, out, h->protocol_version);
    put_raw(m, S_5, out, h->uptime_ms);
    return frame_end(out);
}

int hc_can_unpack_heartbeat(const hc_can_frame *f, hc_msg_heartbeat *out)
{
    const hc_can_message *m;
    int err = out ? check(f, HC_CAN_ID_HEARTBEAT, &m) : -EINVAL;
    if (err) {
        return err;
    }
    out->seq = get_seq(f);
    out->mode = (uint8_t)get_raw(m, S_2, f);
    out->fault_code = (uint8_t)get_raw(m, S_3, f);
    out->protocol_version = (uint8_t)get_raw(m, S_4, f);
    out->uptime_ms = (uint32_t)get_raw(m, S_5, f);
    return 0;
}

int hc_can_pack_cmd_fv(const hc_msg_cmd_fv *v, hc_can_frame *out)
{
    const hc_can_message *m = msg_of(HC_CAN_ID_CMD_FV);
    if (!v || !out || v->seq > 15u || v->cmd_index >= HC_CMD_FV_N_REPORTS) {
        return -EINVAL;
    }
    frame_begin(out, m, v->seq);
    put_raw(m, S_2, out, v->cmd_index);
    put_raw(m, S_3, out, v->cmd_index == HC_CMD_FV_REJECTIONS
                             ? (uint32_t)v->forged | (uint32_t)v->stale << 16
                             : v->last_fv);
    put_raw(m, S_4, out, v->mac);   /* 0 when hc_can_secoc_sign_report signs it next */
    return frame_end(out);
}

int hc_can_unpack_cmd_fv(const hc_can_frame *f, hc_msg_cmd_fv *out)
{
    const hc_can_message *m;
    int err = out ? check(f, HC_CAN_ID_CMD_FV, &m) : -EINVAL;
    if (err) {
        return err;
    }
    out->seq = get_seq(f);
    out->cmd_index = (uint8_t)get_raw(m, S_2, f);
    const uint32_t v = (uint32_t)get_raw(m, S_3, f);
    const int counts = out->cmd_index == HC_CMD_FV_REJECTIONS;
    out->last_fv = counts ? 0u : v;
    out->forged = counts ? (uint16_t)(v & 0xFFFFu) : 0u;
    out->stale = counts ? (uint16_t)(v >> 16) : 0u;
    out->mac = (uint16_t)get_raw(m, S_4, f);
    return 0;
}

int hc_can_pack_security(const hc_msg_security *v, hc_can_frame *out)
{
    const hc_can_message *m = msg_of(HC_CAN_ID_SECURITY);
    if (!v || !out || v->seq > 15u || v->event > 1u || v->locked > 63u) {
        return -EINVAL;
    }
    frame_begin(out, m, v->seq);
    put_raw(m, S_2, out, v->event);
    put_raw(m, S_3, out, v->locked);
    put_raw(m, S_4, out, v->lockouts);
    put_raw(m, S_5, out, v->forged);
    put_raw(m, S_6, out, v->locked_out);
    return frame_end(out);
}

int hc_can_unpack_security(const hc_can_frame *f, hc_msg_security *out)
{
    const hc_can_message *m;
    int err = out ? check(f, HC_CAN_ID_SECURITY, &m) : -EINVAL;
    if (err) {
        return err;
    }
    out->seq = get_seq(f);
    out->event = (uint8_t)get_raw(m, S_2, f);
    out->locked = (uint8_t)get_raw(m, S_3, f);
    out->lockouts = (uint8_t)get_raw(m, S_4, f);
    out->forged = (uint16_t)get_raw(m, S_5, f);
    out->locked_out = (uint16_t)get_raw(m, S_6, f);
    return 0;
}

int hc_can_pack_telem_pos(const hc_msg_telem_pos *t, hc_can_frame *out)
{
    const hc_can_message *m = msg_of(HC_CAN_ID_TELEM_POS);
    if (!t || !out || t->seq > 15u || isnan(t->x_e_m[0]) || isnan(t->x_e_m[1])) {
        return -EINVAL;
    }
    frame_begin(out, m, t->seq);
    put_phys(m, S_2, out, t->x_e_m[0]);
    put_phys(m, S_3, out, t->x_e_m[1]);
    return frame_end(out);
}

int hc_can_unpack_telem_pos(const hc_can_frame *f, hc_msg_telem_pos *out)
{
    const hc_can_message *m;
    int err = out ? check(f, HC_CAN_ID_TELEM_POS, &m) : -EINVAL;
    if (err) {
        return err;
    }
    out->seq = get_seq(f);
    out->x_e_m[0] = get_phys(m, S_2, f);
    out->x_e_m[1] = get_phys(m, S_3, f);
    return 0;
}

int hc_can_pack_telem_force(const hc_msg_telem_force *t, hc_can_frame *out)
{
    const hc_can_message *m = msg_of(HC_CAN_ID_TELEM_FORCE);
    if (!t || !out || t->seq > 15u || isnan(t->f_e_n[0]) || isnan(t->f_e_n[1])) {
        return -EINVAL;
    }
    frame_begin(out, m, t->seq);
    put_phys(m, S_2, out, t->f_e_n[0]);
    put_phys(m, S_3, out, t->f_e_n[1]);
    put_raw(m, S_4, out, t->loop_time_us);
    return frame_end(out);
}

int hc_can_unpack_telem_force(const hc_can_frame *f, hc_msg_telem_force *out)
{
    const hc_can_message *m;
    int err = out ? check(f, HC_CAN_ID_TELEM_FORCE, &m) : -EINVAL;
    if (err) {
        return err;
    }
    out->seq = get_seq(f);
    out->f_e_n[0] = get_phys(m, S_2, f);
    out->f_e_n[1] = get_phys(m, S_3, f);
    out->loop_time_us = (uint16_t)get_raw(m, S_4, f);
    return 0;
}

int hc_can_pack_telem_comp(const hc_msg_telem_comp *t, hc_can_frame *out)
{
    const hc_can_message *m = msg_of(HC_CAN_ID_TELEM_COMP);
    if (!t || !out || t->seq > 15u || isnan(t->h_out_m_s2[0]) || isnan(t->h_out_m_s2[1])) {
        return -EINVAL;
    }
    frame_begin(out, m, t->seq);
    put_phys(m, S_2, out, t->h_out_m_s2[0]);
    put_phys(m, S_3, out, t->h_out_m_s2[1]);
    return frame_end(out);
}

int hc_can_unpack_telem_comp(const hc_can_frame *f, hc_msg_telem_comp *out)
{
    const hc_can_message *m;
    int err = out ? check(f, HC_CAN_ID_TELEM_COMP, &m) : -EINVAL;
    if (err) {
        return err;
    }
    out->seq = get_seq(f);
    out->h_out_m_s2[0] = get_phys(m, S_2, f);
    out->h_out_m_s2[1] = get_phys(m, S_3, f);
    return 0;
}

int hc_can_pack_telem_counters(const hc_msg_telem_counters *t, hc_can_frame *out)
{
    const hc_can_message *m = msg_of(HC_CAN_ID_TELEM_COUNTERS);
    if (!t || !out || t->seq > 15u) {
        return -EINVAL;
    }
    frame_begin(out, m, t->seq);
    put_raw(m, S_2, out, sat_raw(m, S_2, t->rx_errors));
    put_raw(m, S_3, out, sat_raw(m, S_3, t->overruns));
    put_raw(m, S_4, out, sat_raw(m, S_4, t->tx_drops));
    return frame_end(out);
}

int hc_can_unpack_telem_counters(const hc_can_frame *f, hc_msg_telem_counters *out)
{
    const hc_can_message *m;
    int err = out ? check(f, HC_CAN_ID_TELEM_COUNTERS, &m) : -EINVAL;
    if (err) {
        return err;
    }
    out->seq = get_seq(f);
    out->rx_errors = (uint16_t)get_raw(m, S_2, f);
    out->overruns = (uint16_t)get_raw(m, S_3, f);
    out->tx_drops = (uint16_t)get_raw(m, S_4, f);
    return 0;
}

void hc_can_sensor_rx_init(hc_can_sensor_rx *rx)
{
    memset(rx, 0, sizeof *rx);
}

int hc_can_sensor_rx_push(hc_can_sensor_rx *rx, const hc_can_frame *f, hc_msg_sensor_a *a,
                          hc_msg_sensor_b *b)
{
    int k, other, err;
    if (!rx || !f || !a || !b) {
        return -EINVAL;
    }
    if (f->id == HC_CAN_ID_SENSOR_1) {
        k = 0;
    } else if (f->id == HC_CAN_ID_SENSOR_2) {
        k = 1;
    } else {
        return -ENOMSG;
    }
    other = 1 - k;
    if (f->len != HC_CAN_LEN_SENSOR) {
        return -EMSGSIZE;
    }
    if (rx->have[other] && (rx->held[other].data[1] & 0x0Fu) == (f->data[1] & 0x0Fu)) {
        err = k == 0 ? hc_can_unpack_sensor(f, &rx->held[1], a, b)
                     : hc_can_unpack_sensor(&rx->held[0], f, a, b);
        if (err == 0) {
            rx->have[0] = rx->have[1] = 0;
            return 1;
        }
        return err;
    }
    rx->held[k] = *f;
    rx->have[k] = 1;
    return 0;
}

const char *hc_can_unpack_error_name(int err)
{
    switch (err) {
    case 0: return "ok";
    case -EINVAL: return "invalid argument";
    case -ENOMSG: return "unexpected or unknown ID";
    case -EMSGSIZE: return "wrong length";
    case -EBADMSG: return "CRC mismatch";
    case -EPROTO: return "sensor frames of different steps";
    case -EILSEQ: return "reserved bit set";
    case -ERANGE: return "signal out of range";
    case -EALREADY: return "repeated counter";
    case -EACCES: return "MAC mismatch";
    case -ESTALE: return "stale freshness value";
    default: return "unknown error";
    }
}
