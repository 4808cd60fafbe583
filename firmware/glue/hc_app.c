/* hc_app.c: the portable glue between can/proto messages and the core (see hc_app.h). */
#include "hc_app.h"

#include <errno.h>
#include <stddef.h>

/* The core's mode and command numbers are the bus contract's (hc_can_msgs.h). */
#define HC_APP_SAME(a, b) typedef char hc_app_same_##a[((int)(a) == (int)(b)) ? 1 : -1]
HC_APP_SAME(HC_CTRL_DISABLED, HC_MODE_DISABLED);
HC_APP_SAME(HC_CTRL_ARMED, HC_MODE_ARMED);
HC_APP_SAME(HC_CTRL_RUNNING, HC_MODE_RUNNING);
HC_APP_SAME(HC_CTRL_FAULT, HC_MODE_FAULT);
HC_APP_SAME(HC_CTRL_CMD_DISARM, HC_CMD_DISARM);
HC_APP_SAME(HC_CTRL_CMD_ARM, HC_CMD_ARM);
HC_APP_SAME(HC_CTRL_CMD_RUN, HC_CMD_RUN);
HC_APP_SAME(HC_CTRL_CMD_CLEAR_FAULT, HC_CMD_CLEAR_FAULT);
HC_APP_SAME(HC_SECOC_N_IDS, HC_CMD_FV_N_IDS);

void hc_app_config_default(hc_app_config *cfg, const hc_design *design)
{
    hc_ctrl_config_default(&cfg->ctrl, design);
    cfg->heartbeat_div = 100;
    cfg->telem_div = 20;
    cfg->secoc_key = NULL;
    cfg->boot_epoch = 0;
    cfg->secoc_fv_floor = 0;
    cfg->max_cmd_failures_per_ms = 2;
    hc_cmd_budget_config_default(&cfg->cmd_budget);
}

int hc_app_init(hc_app *app, const hc_app_config *cfg, const hc_port *port)
{
    if (cfg == NULL || port == NULL || port->can_send == NULL || port->time_us == NULL ||
        port->panic == NULL || cfg->heartbeat_div == 0 || cfg->telem_div == 0 ||
        cfg->secoc_key == NULL)
        return -EINVAL;
    int rc = hc_ctrl_init(&app->ctrl, &cfg->ctrl);
    if (rc < 0)
        return rc;
    rc = hc_cmd_budget_init(&app->budget, &cfg->cmd_budget, port->time_us(port->ctx));
    if (rc < 0)
        return rc;
    app->port = *port;
    hc_can_e2e_init(&app->e2e);
    hc_cmac_init(&app->cmac, cfg->secoc_key);
    hc_can_secoc_rx_init(&app->secoc, cfg->boot_epoch);
    for (unsigned i = 0; i < HC_SECOC_N_IDS; ++i)
        app->secoc.last_fv[i] = cfg->secoc_fv_floor;
    app->fv_report = HC_CMD_FV_EPOCH;
    app->max_cmd_failures_per_ms = cfg->max_cmd_failures_per_ms;
    app->cmd_failures = 0;
    app->cmd_window_us = port->time_us(port->ctx);
    app->heartbeat_div = cfg->heartbeat_div;
    app->telem_div = cfg->telem_div;
    app->have_s1 = app->have_s2 = 0;
    app->sample_ready = 0;
    app->sample = (hc_ctrl_input){0, 0, {0, 0}, {0, 0}, {0, 0}};
    for (int i = 0; i < HC_APP_TX_N; ++i)
        app->tx_seq[i] = 0;
    app->since_heartbeat = 0;
    app->since_telem = 0;
    app->t_start_us = port->time_us(port->ctx);
    app->t_last_heartbeat_us = app->t_start_us;
    app->loop_time_us = 0;
    app->out = (hc_ctrl_output){{0, 0}, HC_CTRL_DISABLED, 0, 0, 0, 0, {0, 0}, {0, 0}, {0, 0},
                                {0, 0}, {0, 0}};
    app->count = (hc_app_counters){0};
    return 0;
}

int hc_app_sample_ready(const hc_app *app)
{
    return app->sample_ready;
}

static int try_pair(hc_app *app)
{
    if (!app->have_s1 || !app->have_s2 || (app->s1.data[1] & 15u) != (app->s2.data[1] & 15u))
        return 0;
    hc_msg_sensor_a a;
    hc_msg_sensor_b b;
    const int rc = hc_can_unpack_sensor(&app->s1, &app->s2, &a, &b);
    app->have_s1 = app->have_s2 = 0;
    if (rc < 0) {
        app->count.rx_dropped++;
        return rc;
    }
    app->sample.fresh = 1;
    app->sample.seq = a.seq;
    for (int i = 0; i < 2; ++i) {
        app->sample.q_rad[i] = a.q_rad[i];
        app->sample.f_n[i] = a.f_n[i];
        app->sample.qd_rad_s[i] = b.qd_rad_s[i];
    }
    app->sample_ready = 1;
    app->count.samples++;
    return 1;
}

static int command_result(hc_app *app, int rc)
{
    if (rc < 0)
        app->count.cmds_rejected++;
    else
        app->count.cmds++;
    return rc < 0 ? rc : 0;
}

/* hc_can_secoc_verify behind two limits. The verification budget (hc_cmd_budget.h) bounds the
 * tries an attacker gets at the 24-bit MAC: a locked-out ID is dropped unverified. The CPU bound:
 * a failed verification costs two AES blocks (about 8900 instructions on the M4F,
 * firmware/glue/README.md), so at most max_cmd_failures_per_ms of them run per millisecond;
 * past that, command frames are dropped unverified until the next one. */
static int verify_command(hc_app *app, const hc_can_frame *f)
{
    const unsigned idx = (unsigned)(f->id - HC_CAN_ID_CMD_MODE);
    const uint64_t now = app->port.time_us(app->port.ctx);
    if (app->secoc.epoch == HC_BOOT_EPOCH_NONE) {   /* not an attack: no budget, no AES */
        app->count.cmds_no_epoch++;
        return -ESTALE;
    }
    if (hc_cmd_budget_locked(&app->budget, idx, now)) {
        app->count.cmds_locked++;
        return -EPERM;
    }
    if (app->max_cmd_failures_per_ms != 0) {
        if (now - app->cmd_window_us >= 1000u) {
            app->cmd_window_us = now;
            app->cmd_failures = 0;
        }
        if (app->cmd_failures >= app->max_cmd_failures_per_ms) {
            app->count.cmds_throttled++;
            return -EBUSY;
        }
    }
    const int rc = hc_can_secoc_verify(&app->cmac, &app->secoc, f, NULL);
    if (rc == -EACCES)
        app->count.cmds_forged++;
    else if (rc == -ESTALE)
        app->count.cmds_stale++;
    if (rc < 0 && app->cmd_failures < 0xffffu)
        app->cmd_failures++;
    if (rc == -EACCES || rc == -ESTALE)
        hc_cmd_budget_failure(&app->budget, idx, now);
    return rc;
}

int hc_app_rx(hc_app *app, const hc_can_frame *f)
{
    app->count.rx_frames++;
    if (f == NULL)
        return -EINVAL;
    int rc;
    switch (f->id) {
    case HC_CAN_ID_SENSOR_1:
    case HC_CAN_ID_SENSOR_2:
        rc = hc_can_e2e_check(&app->e2e, f);
        break;
    case HC_CAN_ID_CMD_MODE:
    case HC_CAN_ID_CMD_X_D:
    case HC_CAN_ID_CMD_Z_D:
    case HC_CAN_ID_CMD_FX_D:
    case HC_CAN_ID_CMD_FZ_D:
        /* CRC, length, reserved bits and ranges first (cheap, and a corrupted frame is not an
         * attack), then the MAC and freshness; the counter is the FV's low bits, so the E2E
         * counter rule is not applied to it. */
        rc = hc_can_e2e_check_data(&app->e2e, f);
        if (rc < 0)
            break;
        rc = verify_command(app, f);
        break;
    case HC_CAN_ID_CMD_FV:
        /* never our own (a CAN controller does not receive what it sends): another node
         * speaks for this controller, an attack on the operators' resynchronisation */
        app->count.cmd_fv_forged++;
        app->count.rx_dropped++;
        hc_cmd_budget_latch_event(&app->budget);
        return -EACCES;
    default:
        app->count.rx_dropped++;
        app->count.rx_unknown++;
        return -ENOMSG;   /* our own transmissions or another node's traffic */
    }
    if (rc < 0) {
        app->count.rx_dropped++;
        return rc;
    }
    switch (f->id) {
    case HC_CAN_ID_SENSOR_1:
        app->s1 = *f;
        app->have_s1 = 1;
        return try_pair(app);
    case HC_CAN_ID_SENSOR_2:
        app->s2 = *f;
        app->have_s2 = 1;
        return try_pair(app);
    case HC_CAN_ID_CMD_MODE: {
        hc_msg_cmd_mode m;
        rc = hc_can_unpack_cmd_mode(f, &m);
        if (rc < 0)
            break;
        /* an authentic, fresh CLEAR_FAULT acknowledges the SECURITY event, whatever the mode */
        if (m.cmd == HC_CMD_CLEAR_FAULT)
            hc_cmd_budget_clear_event(&app->budget);
        return command_result(app, hc_ctrl_command(&app->ctrl, m.cmd));
    }
    case HC_CAN_ID_CMD_X_D:
    case HC_CAN_ID_CMD_Z_D: {
        hc_msg_cmd_pos m;
        uint32_t id;
        rc = hc_can_unpack_cmd_pos(f, &id, &m);
        if (rc < 0)
            break;
        const int axis = id == HC_CAN_ID_CMD_X_D ? HC_SP_X : HC_SP_Z;
        return command_result(app, hc_ctrl_set_setpoint(&app->ctrl, axis, m.pos_m, m.ramp_s));
    }
    default: {   /* HC_CAN_ID_CMD_FX_D, HC_CAN_ID_CMD_FZ_D */
        hc_msg_cmd_force m;
        uint32_t id;
        rc = hc_can_unpack_cmd_force(f, &id, &m);
        if (rc < 0)
            break;
        const int axis = id == HC_CAN_ID_CMD_FX_D ? HC_SP_FX : HC_SP_FZ;
        return command_result(app, hc_ctrl_set_setpoint(&app->ctrl, axis, m.f_n, m.ramp_s));
    }
    }
    app->count.rx_dropped++;
    return rc;
}

static void send(hc_app *app, int rc_pack, const hc_can_frame *f)
{
    if (rc_pack < 0 || app->port.can_send(app->port.ctx, f) < 0)
        app->count.tx_drops++;
    else
        app->count.tx_frames++;
}

static uint8_t next_seq(hc_app *app, int which)
{
    const uint8_t s = app->tx_seq[which];
    app->tx_seq[which] = (uint8_t)((s + 1u) & 15u);
    return s;
}

static uint16_t sat16(uint32_t v)
{
    return v > 0xffffu ? 0xffffu : (uint16_t)v;
}

static void send_heartbeat(hc_app *app, uint64_t now_us)
{
    hc_can_frame f;
    hc_msg_heartbeat hb;
    hb.seq = next_seq(app, HC_APP_TX_HEARTBEAT);
    hb.mode = app->ctrl.mode;
    hb.fault_code = app->ctrl.fault;
    hb.protocol_version = HC_PROTOCOL_VERSION;
    hb.uptime_ms = (uint32_t)((now_us - app->t_start_us) / 1000u);
    send(app, hc_can_pack_heartbeat(&hb, &f), &f);
    app->t_last_heartbeat_us = now_us;
    app->since_heartbeat = 0;

    /* the freshness report, signed: the boot epoch, the rejection counts, then each command
     * ID, in turn (resynchronisation) */
    hc_msg_cmd_fv v;
    v.seq = next_seq(app, HC_APP_TX_CMD_FV);
    v.cmd_index = app->fv_report;
    v.last_fv = app->fv_report == HC_CMD_FV_EPOCH        ? app->secoc.epoch
                : app->fv_report == HC_CMD_FV_REJECTIONS ? 0u
                                                         : app->secoc.last_fv[app->fv_report];
    v.forged = sat16(app->count.cmds_forged);
    v.stale = sat16(app->count.cmds_stale);
    v.mac = 0;   /* hc_can_secoc_sign_report writes it */
    app->fv_report = (uint8_t)((app->fv_report + 1u) % HC_CMD_FV_N_REPORTS);
    int rc = hc_can_pack_cmd_fv(&v, &f);
    if (rc > 0)
        rc = hc_can_secoc_sign_report(&app->cmac, &f);
    send(app, rc, &f);

    /* the verification budget: the latched SECURITY event and the lockouts */
    hc_msg_security sec;
    sec.seq = next_seq(app, HC_APP_TX_SECURITY);
    sec.event = app->budget.security_event;
    sec.locked = hc_cmd_budget_locked_mask(&app->budget, now_us);
    sec.lockouts = (uint8_t)(app->budget.lockouts > 255u ? 255u : app->budget.lockouts);
    sec.forged = sat16(app->count.cmds_forged);
    sec.locked_out = sat16(app->count.cmds_locked);
    send(app, hc_can_pack_security(&sec, &f), &f);
}


static void send_telemetry(hc_app *app)
{
    const hc_ctrl_output *o = &app->out;
    hc_can_frame f;
    hc_msg_telem_pos p;
    p.seq = next_seq(app, HC_APP_TX_POS);
    hc_msg_telem_force fe;
    fe.seq = next_seq(app, HC_APP_TX_FORCE);
    hc_msg_telem_comp cm;
    cm.seq = next_seq(app, HC_APP_TX_COMP);
    for (int i = 0; i < 2; ++i) {
        p.x_e_m[i] = o->x_d_m[i] - o->x_m[i];           /* eq 2's x_e */
        fe.f_e_n[i] = o->f_d_n[i] - o->f_n[i];          /* eq 9's f_e */
        cm.h_out_m_s2[i] = o->y[i];
    }
    fe.loop_time_us = app->loop_time_us;
    send(app, hc_can_pack_telem_pos(&p, &f), &f);
    send(app, hc_can_pack_telem_force(&fe, &f), &f);
    send(app, hc_can_pack_telem_comp(&cm, &f), &f);
    hc_msg_telem_counters c;
    c.seq = next_seq(app, HC_APP_TX_COUNTERS);
    c.rx_errors = sat16(hc_can_e2e_total_errors(&app->e2e));
    c.overruns = sat16(app->count.overruns);
    c.tx_drops = sat16(app->count.tx_drops);
    send(app, hc_can_pack_telem_counters(&c, &f), &f);
    app->since_telem = 0;
}

void hc_app_step(hc_app *app)
{
    hc_ctrl_input none = {0, 0, {0, 0}, {0, 0}, {0, 0}};
    const hc_ctrl_input *in = app->sample_ready ? &app->sample : &none;
    const uint64_t t0 = app->port.time_us(app->port.ctx);
    hc_ctrl_step(&app->ctrl, in, &app->out);
    const uint64_t t1 = app->port.time_us(app->port.ctx);
    app->loop_time_us = (uint16_t)(t1 - t0 > 0xffffu ? 0xffffu : t1 - t0);
    app->sample_ready = 0;

    hc_msg_torque m;
    hc_can_frame f;
    m.seq = next_seq(app, HC_APP_TX_TORQUE);
    m.echo_seq = app->out.echo_seq;
    m.mode = app->out.mode;
    m.saturated = app->out.saturated;
    m.fault = app->out.fault != HC_FAULT_NONE;
    m.tau_nm[0] = app->out.tau_nm[0];
    m.tau_nm[1] = app->out.tau_nm[1];
    send(app, hc_can_pack_torque(&m, &f), &f);

    if (++app->since_heartbeat >= app->heartbeat_div)
        send_heartbeat(app, t1);
    if (++app->since_telem >= app->telem_div)
        send_telemetry(app);
}

void hc_app_idle(hc_app *app)
{
    const uint64_t now = app->port.time_us(app->port.ctx);
    if (now - app->t_last_heartbeat_us >= (uint64_t)HC_CAN_HEARTBEAT_PERIOD_MS * 1000u)
        send_heartbeat(app, now);
}

void hc_app_report_overrun(hc_app *app)
{
    app->count.overruns++;
}

void hc_app_report_late(hc_app *app)
{
    app->count.late++;
}
