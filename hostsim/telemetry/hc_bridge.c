/* hc_bridge.c: see hc_bridge.h. */
#include "hc_bridge.h"

#include <errno.h>
#include <string.h>

int hc_bridge_init(hc_bridge *b, const hc_bridge_config *cfg)
{
    if (b == NULL || cfg == NULL || cfg->bus_period_us <= 0 || cfg->window_us <= 0 ||
        cfg->bitrate_bps <= 0)
        return -EINVAL;
    memset(b, 0, sizeof *b);
    b->cfg = *cfg;
    hc_can_e2e_init(&b->e2e);
    b->t_first_us = -1;
    return 0;
}

uint16_t hc_bridge_crc15(const uint8_t *bytes, int nbits)
{
    uint16_t crc = 0;
    for (int i = 0; i < nbits; i++) {
        int bit = (bytes[i / 8] >> (7 - i % 8)) & 1;
        int nxt = bit ^ ((crc >> 14) & 1);
        crc = (uint16_t)((crc << 1) & 0x7fff);
        if (nxt) crc ^= 0x4599;
    }
    return crc;
}

static void put_bits(uint8_t *buf, int *n, uint32_t v, int width)
{
    for (int i = width - 1; i >= 0; i--) {
        if ((v >> i) & 1u) buf[*n / 8] |= (uint8_t)(0x80u >> (*n % 8));
        (*n)++;
    }
}

int hc_bridge_frame_bits(const hc_can_frame *f)
{
    if (f == NULL || f->id > 0x7ffu || f->len > 8u) return -EINVAL;
    uint8_t buf[16];
    memset(buf, 0, sizeof buf);
    int n = 0;
    put_bits(buf, &n, 0, 1);          /* SOF, dominant */
    put_bits(buf, &n, f->id, 11);     /* identifier, MSB first */
    put_bits(buf, &n, 0, 3);          /* RTR (data frame), IDE (standard), r0 */
    put_bits(buf, &n, f->len, 4);     /* DLC */
    for (unsigned i = 0; i < f->len; i++) put_bits(buf, &n, f->data[i], 8);
    put_bits(buf, &n, hc_bridge_crc15(buf, n), 15);
    /* Stuffing: after five equal bits the transmitter inserts one complement bit, which
     * itself starts the next run. */
    int stuffed = 0, run = 0, last = -1;
    for (int i = 0; i < n; i++) {
        int bit = (buf[i / 8] >> (7 - i % 8)) & 1;
        if (bit == last) {
            run++;
        } else {
            last = bit;
            run = 1;
        }
        if (run == 5) {
            stuffed++;
            last = !bit;
            run = 1;
        }
    }
    return n + stuffed + 1 /* CRC delim */ + 2 /* ACK slot, delim */ + 7 /* EOF */ + 3 /* IFS */;
}

static hc_bridge_id_stats *id_slot(hc_bridge *b, uint32_t id)
{
    int i = 0;
    while (i < b->n_ids && b->ids[i].id < id) i++;
    if (i < b->n_ids && b->ids[i].id == id) return &b->ids[i];
    if (b->n_ids == 16) return NULL;
    memmove(&b->ids[i + 1], &b->ids[i], (size_t)(b->n_ids - i) * sizeof b->ids[0]);
    b->ids[i].id = id;
    b->ids[i].frames = 0;
    b->n_ids++;
    return &b->ids[i];
}

void hc_bridge_set_rx_overflow(hc_bridge *b, int64_t total)
{
    if (b) b->rx_overflow = total;
}

void hc_bridge_bus(hc_bridge *b, int64_t t_us, hinfcontact_bus_t *out)
{
    memset(out, 0, sizeof *out);
    out->utime = t_us;
    out->bitrate_bps = b->cfg.bitrate_bps;
    /* Forget frames older than the window. */
    while (b->ring_len > 0) {
        int tail = (b->ring_head - b->ring_len + HC_BRIDGE_RING) % HC_BRIDGE_RING;
        if (b->ring[tail].t_us > t_us - b->cfg.window_us) break;
        b->ring_len--;
    }
    int64_t span = b->cfg.window_us;
    if (b->t_first_us >= 0 && t_us - b->t_first_us < span) span = t_us - b->t_first_us;
    out->window_s = (double)span / 1e6;
    out->n_ids = b->n_ids;
    int64_t in_window[16] = {0};
    int64_t bits = 0;
    for (int k = 0; k < b->ring_len; k++) {
        int idx = (b->ring_head - 1 - k + HC_BRIDGE_RING) % HC_BRIDGE_RING;
        bits += b->ring[idx].bits;
        for (int i = 0; i < b->n_ids; i++)
            if (b->ids[i].id == b->ring[idx].id) in_window[i]++;
    }
    for (int i = 0; i < b->n_ids; i++) {
        out->id[i] = (int32_t)b->ids[i].id;
        out->frames[i] = b->ids[i].frames;
        out->frames_per_s[i] = span > 0 ? (double)in_window[i] * 1e6 / (double)span : 0.0;
        const hc_can_e2e_counts *c = hc_can_e2e_counts_of(&b->e2e, b->ids[i].id);
        if (c != NULL) {
            out->lost[i] = c->lost;
            out->crc_errors[i] = c->crc_errors;
        }
    }
    int64_t bad = b->e2e.unknown_id;
    for (unsigned m = 0; m < HC_CAN_N_MESSAGES; m++) {
        const hc_can_e2e_counts *c = &b->e2e.msg[m];
        bad += c->len_errors + c->reserved_errors + c->range_errors + c->repeats;
    }
    out->bad_frames = bad;
    out->late = b->late;
    out->rx_overflow = b->rx_overflow;
    out->bus_load = span > 0 ? (double)bits * 1e6 / ((double)b->cfg.bitrate_bps * (double)span)
                             : 0.0;
}

static void decode(hc_bridge *b, const hc_can_frame *f, int64_t t_us, int *due)
{
    hinfcontact_controller_t *c = &b->ctl;
    switch (f->id) {
    case HC_CAN_ID_SENSOR_1:
        b->sensor_seq = (uint8_t)(f->data[1] & 0x0fu); /* the counter, bits 8..11 */
        b->have_sensor = 1;
        break;
    case HC_CAN_ID_TORQUE: {
        hc_msg_torque m;
        if (hc_can_unpack_torque(f, &m) != 0) break;
        c->torque_frames++;
        c->torque_seq = (int8_t)m.seq;
        c->echo_seq = (int8_t)m.echo_seq;
        c->tau_nm[0] = m.tau_nm[0];
        c->tau_nm[1] = m.tau_nm[1];
        c->mode = (int8_t)m.mode;
        c->saturated = m.saturated ? 1 : 0;
        c->fault = m.fault ? 1 : 0;
        if (b->have_sensor && m.echo_seq != b->sensor_seq) b->late++;
        c->utime = t_us;
        *due |= HC_BRIDGE_CONTROLLER;
        break;
    }
    case HC_CAN_ID_HEARTBEAT: {
        hc_msg_heartbeat m;
        if (hc_can_unpack_heartbeat(f, &m) != 0) break;
        c->heartbeat_frames++;
        c->fault_code = m.fault_code;
        c->protocol_version = m.protocol_version;
        c->uptime_s = (double)m.uptime_ms * 1e-3;
        c->mode = (int8_t)m.mode;
        break;
    }
    case HC_CAN_ID_CMD_FV: {
        hc_msg_cmd_fv m;
        if (hc_can_unpack_cmd_fv(f, &m) != 0) break;
        c->cmd_fv_frames++;
        if (m.cmd_index == HC_CMD_FV_REJECTIONS) {   /* the bridge has no key: unverified */
            c->cmds_forged = m.forged;
            c->cmds_stale = m.stale;
        }
        break;
    }
    case HC_CAN_ID_TELEM_POS: {
        hc_msg_telem_pos m;
        if (hc_can_unpack_telem_pos(f, &m) != 0) break;
        c->telemetry_frames++;
        c->x_e_m[0] = m.x_e_m[0];
        c->x_e_m[1] = m.x_e_m[1];
        break;
    }
    case HC_CAN_ID_TELEM_FORCE: {
        hc_msg_telem_force m;
        if (hc_can_unpack_telem_force(f, &m) != 0) break;
        c->telemetry_frames++;
        c->f_e_n[0] = m.f_e_n[0];
        c->f_e_n[1] = m.f_e_n[1];
        c->loop_time_us = m.loop_time_us;
        break;
    }
    case HC_CAN_ID_TELEM_COMP: {
        hc_msg_telem_comp m;
        if (hc_can_unpack_telem_comp(f, &m) != 0) break;
        c->telemetry_frames++;
        c->comp_y_m_s2[0] = m.h_out_m_s2[0];
        c->comp_y_m_s2[1] = m.h_out_m_s2[1];
        break;
    }
    case HC_CAN_ID_TELEM_COUNTERS: {
        hc_msg_telem_counters m;
        if (hc_can_unpack_telem_counters(f, &m) != 0) break;
        c->telemetry_frames++;
        c->rx_errors = m.rx_errors;
        c->overruns = m.overruns;
        break;
    }
    default: /* sensor 2, operator commands: nothing for the controller channel */
        break;
    }
}

int hc_bridge_feed(hc_bridge *b, int64_t t_us, const hc_can_frame *f,
                   hinfcontact_controller_t *ctl_out, hinfcontact_bus_t *bus_out)
{
    if (b == NULL || f == NULL) return 0;
    int due = 0;
    if (b->t_first_us < 0) {
        b->t_first_us = t_us;
        b->next_bus_us = t_us + b->cfg.bus_period_us;
    }
    /* A bus period that ended before this frame is reported first, without it. */
    if (t_us >= b->next_bus_us) {
        if (bus_out != NULL) hc_bridge_bus(b, b->next_bus_us, bus_out);
        due |= HC_BRIDGE_BUS;
        /* one message per feed: after a silence, skip to the period holding this frame */
        int64_t periods = (t_us - b->next_bus_us) / b->cfg.bus_period_us + 1;
        b->next_bus_us += periods * b->cfg.bus_period_us;
    }
    hc_bridge_id_stats *s = id_slot(b, f->id);
    if (s != NULL) s->frames++;
    else b->id_overflow++;
    int bits = hc_bridge_frame_bits(f);
    if (bits > 0) {
        if (b->ring_len == HC_BRIDGE_RING) {
            b->ring_len--;
            b->ring_dropped++;
        }
        b->ring[b->ring_head].t_us = t_us;
        b->ring[b->ring_head].id = f->id;
        b->ring[b->ring_head].bits = (uint16_t)bits;
        b->ring_head = (b->ring_head + 1) % HC_BRIDGE_RING;
        b->ring_len++;
    }
    if (hc_can_e2e_check(&b->e2e, f) >= 0) decode(b, f, t_us, &due);
    if ((due & HC_BRIDGE_CONTROLLER) && ctl_out != NULL) *ctl_out = b->ctl;
    return due;
}
