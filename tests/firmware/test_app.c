/* test_app.c: the portable glue (firmware/glue/hc_app) over a fake port: sensor frames in,
 * torque frames out echoing the counter; commands and setpoints through their frames; every
 * corrupted frame dropped before it reaches the core; lost frames bridged then faulted;
 * heartbeat and telemetry cadence and contents. Frames are built with can/proto's pack. */
#include "fw_test_util.h"

#include <errno.h>
#include <math.h>
#include <string.h>

#include "hc_app.h"

#define MAX_TX 4096

typedef struct fake_port {
    hc_can_frame tx[MAX_TX];
    int n_tx;
    uint64_t now_us;
    int fail_send;
} fake_port;

static int fake_send(void *ctx, const hc_can_frame *f)
{
    fake_port *p = ctx;
    if (p->fail_send)
        return -ENOBUFS;
    if (p->n_tx < MAX_TX)
        p->tx[p->n_tx++] = *f;
    return 0;
}

static uint64_t fake_time(void *ctx)
{
    return ((fake_port *)ctx)->now_us;
}

static void fake_panic(void *ctx, const char *why)
{
    (void)ctx;
    fail_msg("panic: %s", why);
}

static fake_port fp;
static fw_test_design td;
static hc_app app;
static uint8_t seq;

/* The command key of the tests: RFC 4493's example key, passed explicitly (never the build's). */
static const uint8_t test_key[16] = {0x2b, 0x7e, 0x15, 0x16, 0x28, 0xae, 0xd2, 0xa6,
                                     0xab, 0xf7, 0x15, 0x88, 0x09, 0xcf, 0x4f, 0x3c};
static hc_cmac_key op_key;        /* the operator's copy */
static uint32_t op_fv[HC_SECOC_N_IDS];   /* the operator's next FV per command ID */
static uint32_t op_epoch;                /* the controller boot epoch the operator signs for */

/* Sign a packed command frame with the operator's next FV of its ID (the counter is set to the
 * FV's low bits before the MAC and CRC). */
static uint32_t sign_next(hc_can_frame *f)
{
    const uint32_t fv = op_fv[f->id - HC_CAN_ID_CMD_MODE]++;
    f->data[1] = (uint8_t)((f->data[1] & 0xF0u) | (fv & 15u));
    assert_int_equal(HC_CAN_LEN_CMD, hc_can_secoc_sign(&op_key, op_epoch, fv, f));
    return fv;
}

/* q = (0, 90 deg): gravity by hand (3 g, 0) */
static void sensor_frames(hc_can_frame f[2], uint8_t s, float fz)
{
    hc_msg_sensor_a a = {s, {0.0f, 1.5707963f}, {0.0f, fz}};
    hc_msg_sensor_b b = {s, {0.0f, 0.0f}};
    assert_int_equal(2, hc_can_pack_sensor(&a, &b, f));
}

/* Both frames of the next step; returns hc_app_rx of the second. */
static int feed(float fz)
{
    hc_can_frame f[2];
    sensor_frames(f, seq, fz);
    seq = (uint8_t)((seq + 1) & 15);
    assert_int_equal(0, hc_app_rx(&app, &f[0]));
    return hc_app_rx(&app, &f[1]);
}

static hc_can_frame mode_frame(int cmd)
{
    hc_msg_cmd_mode m = {0, (uint8_t)cmd};
    hc_can_frame f;
    assert_true(hc_can_pack_cmd_mode(&m, &f) > 0);
    sign_next(&f);
    return f;
}

static int mode_cmd(int cmd)
{
    const hc_can_frame f = mode_frame(cmd);
    return hc_app_rx(&app, &f);
}

static const hc_can_frame *last_tx(uint32_t id)
{
    for (int i = fp.n_tx - 1; i >= 0; --i)
        if (fp.tx[i].id == id)
            return &fp.tx[i];
    return NULL;
}

static int count_tx(uint32_t id)
{
    int n = 0;
    for (int i = 0; i < fp.n_tx; ++i)
        n += fp.tx[i].id == id;
    return n;
}

static hc_msg_torque last_torque(void)
{
    const hc_can_frame *f = last_tx(HC_CAN_ID_TORQUE);
    assert_non_null(f);
    hc_msg_torque m;
    assert_int_equal(0, hc_can_unpack_torque(f, &m));
    return m;
}

static int setup(void **state)
{
    (void)state;
    memset(&fp, 0, sizeof fp);
    seq = 0;
    hc_cmac_init(&op_key, test_key);
    op_epoch = 0;
    for (unsigned i = 0; i < HC_SECOC_N_IDS; ++i)
        op_fv[i] = 1;
    fw_test_design_init(&td, 0);
    td.d.a = td.d.b = td.d.c = td.d.l = NULL;
    td.dd[0] = td.dd[3] = 0.01f;
    hc_app_config cfg;
    hc_app_config_default(&cfg, &td.d);
    cfg.secoc_key = test_key;
    /* the classification tests send dozens of bad commands: a budget they do not reach
     * (test_secoc_lockout runs the defaults) */
    cfg.cmd_budget.max_failures_per_id = 1000;
    cfg.cmd_budget.max_failures_total = 1000;
    const hc_port port = {&fp, fake_send, fake_time, fake_panic};
    return hc_app_init(&app, &cfg, &port) == 0 ? 0 : -1;
}

static void test_step_echo_and_modes(void **state)
{
    (void)state;
    hc_app_step(&app);                            /* no sample yet: DISABLED, zero torque */
    hc_msg_torque t = last_torque();
    EXPECT_EQ(HC_MODE_DISABLED, t.mode);
    EXPECT_NEAR(0, t.tau_nm[0], 0);
    for (int k = 0; k < 5; ++k) {
        EXPECT_EQ(1, feed(0));
        assert_true(hc_app_sample_ready(&app));
        hc_app_step(&app);
        assert_false(hc_app_sample_ready(&app));
        t = last_torque();
        EXPECT_EQ((seq - 1) & 15, t.echo_seq);   /* answers the step it was computed from */
        EXPECT_EQ((k + 1) & 15, t.seq);           /* its own counter */
    }
    EXPECT_EQ(0, mode_cmd(HC_CMD_ARM));
    feed(0);
    hc_app_step(&app);
    t = last_torque();
    EXPECT_EQ(HC_MODE_ARMED, t.mode);
    EXPECT_NEAR(3 * 9.81, t.tau_nm[0], 0.01);    /* gravity hold, within the frame's 0.005 N m */
    EXPECT_EQ(0, mode_cmd(HC_CMD_RUN));
    feed(0);
    hc_app_step(&app);
    EXPECT_EQ(HC_MODE_RUNNING, last_torque().mode);
    EXPECT_EQ(-EPERM, mode_cmd(HC_CMD_CLEAR_FAULT));
    EXPECT_EQ(1, app.count.cmds_rejected);
}

static void test_setpoint_frames(void **state)
{
    (void)state;
    feed(0);
    hc_app_step(&app);
    mode_cmd(HC_CMD_ARM);
    mode_cmd(HC_CMD_RUN);
    hc_msg_cmd_pos zp = {0, 1.5f, 0.0f};
    hc_msg_cmd_force fz = {0, -12.5f, 0.0f};
    hc_can_frame f;
    assert_true(hc_can_pack_cmd_pos(HC_CAN_ID_CMD_Z_D, &zp, &f) > 0);
    sign_next(&f);
    EXPECT_EQ(0, hc_app_rx(&app, &f));
    assert_true(hc_can_pack_cmd_force(HC_CAN_ID_CMD_FZ_D, &fz, &f) > 0);
    sign_next(&f);
    EXPECT_EQ(0, hc_app_rx(&app, &f));
    feed(0);
    hc_app_step(&app);
    EXPECT_NEAR(1.5, app.out.x_d_m[1], 1e-5);
    EXPECT_NEAR(-12.5, app.out.f_d_n[1], 1e-5);
    EXPECT_NEAR(2.0, app.out.x_d_m[0], 1e-5);    /* x_d stays where RUN started */
    /* beyond the arm's 4 m reach but inside the signal's range: the core, not pack, refuses */
    hc_msg_cmd_pos xp = {0, 4.5f, 0.0f};
    assert_true(hc_can_pack_cmd_pos(HC_CAN_ID_CMD_X_D, &xp, &f) > 0);
    sign_next(&f);
    assert_true(hc_app_rx(&app, &f) < 0);
}

/* Corrupted frames are dropped by the E2E check and never reach the core. */
static void test_bad_frames_dropped(void **state)
{
    (void)state;
    hc_can_frame f[2];
    sensor_frames(f, seq, 0);
    f[1].data[3] ^= 0x10;                          /* payload bit flip: CRC fails */
    EXPECT_EQ(0, hc_app_rx(&app, &f[0]));
    EXPECT_EQ(-EBADMSG, hc_app_rx(&app, &f[1]));
    assert_false(hc_app_sample_ready(&app));
    sensor_frames(f, seq, 0);
    f[0].len = 7;                                  /* wrong DLC */
    assert_true(hc_app_rx(&app, &f[0]) < 0);
    hc_can_frame other = {0x7ff, 2, {0}};
    EXPECT_EQ(-ENOMSG, hc_app_rx(&app, &other));
    seq = 5;
    EXPECT_EQ(1, feed(0));
    hc_can_frame dup[2];
    sensor_frames(dup, 5, 0);                       /* the same step again: a repeat */
    EXPECT_EQ(-EALREADY, hc_app_rx(&app, &dup[0]));
    EXPECT_EQ(4, app.count.rx_dropped);
    assert_true(hc_can_e2e_total_errors(&app.e2e) >= 3);
}

/* Lockstep: steps run only on complete samples; a step whose frames were lost shows as a
 * counter gap. Two lost steps are bridged, three latch SENSOR_TIMEOUT (the heartbeat says so). */
static void test_lost_steps(void **state)
{
    (void)state;
    feed(0);
    hc_app_step(&app);
    mode_cmd(HC_CMD_ARM);
    mode_cmd(HC_CMD_RUN);
    feed(0);
    hc_app_step(&app);
    seq = (uint8_t)((seq + 2) & 15);               /* two steps lost */
    feed(0);
    hc_app_step(&app);
    EXPECT_EQ(HC_MODE_RUNNING, last_torque().mode);
    seq = (uint8_t)((seq + 3) & 15);               /* three steps lost */
    feed(0);
    hc_app_step(&app);
    hc_msg_torque t = last_torque();
    EXPECT_EQ(HC_MODE_FAULT, t.mode);
    EXPECT_EQ(1, t.fault);
    EXPECT_NEAR(3 * 9.81, t.tau_nm[0], 0.01);
    for (int k = 0; k < 100; ++k) {
        feed(0);
        hc_app_step(&app);
    }
    const hc_can_frame *f = last_tx(HC_CAN_ID_HEARTBEAT);
    assert_non_null(f);
    hc_msg_heartbeat hb;
    assert_int_equal(0, hc_can_unpack_heartbeat(f, &hb));
    EXPECT_EQ(HC_MODE_FAULT, hb.mode);
    EXPECT_EQ(HC_FAULT_SENSOR_TIMEOUT, hb.fault_code);
    EXPECT_EQ(HC_PROTOCOL_VERSION, hb.protocol_version);
}

static void test_heartbeat_and_telemetry(void **state)
{
    (void)state;
    for (int k = 0; k < 200; ++k) {
        fp.now_us += 1000;
        feed(0);
        hc_app_step(&app);
        if (k == 0) {
            mode_cmd(HC_CMD_ARM);
            mode_cmd(HC_CMD_RUN);
        }
        if (k == 19) {
            hc_app_idle(&app);   /* a heartbeat was sent less than 100 ms ago: nothing */
        }
    }
    /* 200 steps: 2 heartbeats (every 100) each with a CMD_FV and a SECURITY, 10 bursts of 4
     * telemetry frames (every 20) */
    EXPECT_EQ(200 + 2 * 3 + 40, app.count.tx_frames);
    EXPECT_EQ(2, count_tx(HC_CAN_ID_HEARTBEAT));
    EXPECT_EQ(2, count_tx(HC_CAN_ID_CMD_FV));
    EXPECT_EQ(2, count_tx(HC_CAN_ID_SECURITY));
    EXPECT_EQ(10, count_tx(HC_CAN_ID_TELEM_POS));
    EXPECT_EQ(10, count_tx(HC_CAN_ID_TELEM_COMP));
    EXPECT_EQ(0, app.count.tx_drops);
    const hc_can_frame *f = last_tx(HC_CAN_ID_TELEM_COUNTERS);
    assert_non_null(f);
    hc_msg_telem_counters c;
    assert_int_equal(0, hc_can_unpack_telem_counters(f, &c));
    EXPECT_EQ(9, c.seq);                           /* 10th burst, counter from 0 */
    f = last_tx(HC_CAN_ID_TELEM_POS);
    hc_msg_telem_pos p;
    assert_int_equal(0, hc_can_unpack_telem_pos(f, &p));
    EXPECT_NEAR(0, p.x_e_m[0], 1e-5);              /* at rest at the setpoint */
    assert_true(count_tx(HC_CAN_ID_TELEM_FORCE) >= 1);
    /* idle heartbeat: 100 ms with no step sends one */
    const uint32_t before = app.count.tx_frames;
    fp.now_us += 100000;
    hc_app_idle(&app);
    EXPECT_EQ(before + 3, app.count.tx_frames);
    hc_msg_heartbeat hb;
    assert_int_equal(0, hc_can_unpack_heartbeat(last_tx(HC_CAN_ID_HEARTBEAT), &hb));
    EXPECT_EQ(300, hb.uptime_ms);
    /* a full transmit queue drops and counts, the loop goes on */
    fp.fail_send = 1;
    feed(0);
    hc_app_step(&app);
    EXPECT_EQ(1, app.count.tx_drops);
}

/* ---- authenticated commands (can/proto/hc_can_secoc.h) ----------------------------------- */

static hc_ctrl ctrl_before;
static hc_can_secoc_rx secoc_before;

static void snapshot(void)
{
    memcpy(&ctrl_before, &app.ctrl, sizeof ctrl_before);
    secoc_before = app.secoc;
}

/* The whole controller state (and the accepted FVs) are what they were at snapshot(). */
static void assert_unchanged(const char *what)
{
    if (memcmp(&ctrl_before, &app.ctrl, sizeof ctrl_before) != 0)
        fail_msg("%s changed the controller state (mode %d -> %d)", what, ctrl_before.mode,
                 app.ctrl.mode);
    if (memcmp(secoc_before.last_fv, app.secoc.last_fv, sizeof secoc_before.last_fv) != 0 ||
        secoc_before.accepted != app.secoc.accepted)
        fail_msg("%s moved the accepted freshness values", what);
}

/* An ARMED controller after k sensor steps; the mode FV accepted so far is 1 (the ARM). */
static void arm_once(void)
{
    feed(0);
    hc_app_step(&app);
    EXPECT_EQ(0, mode_cmd(HC_CMD_ARM));
    EXPECT_EQ(HC_CTRL_ARMED, app.ctrl.mode);
    EXPECT_EQ(1, app.secoc.last_fv[0]);
}

static hc_can_frame zd_frame(float z_m)
{
    hc_msg_cmd_pos m = {0, z_m, 0.5f};
    hc_can_frame f;
    assert_true(hc_can_pack_cmd_pos(HC_CAN_ID_CMD_Z_D, &m, &f) > 0);
    return f;
}

static void test_secoc_genuine_accepted(void **state)
{
    (void)state;
    arm_once();
    hc_can_frame f = zd_frame(1.5f);
    EXPECT_EQ(1, sign_next(&f));
    snapshot();
    EXPECT_EQ(0, hc_app_rx(&app, &f));
    EXPECT_EQ(1, app.ctrl.target_set[HC_SP_Z]);       /* it reached the core */
    EXPECT_NEAR(1.5, app.ctrl.target[HC_SP_Z], 1e-5);
    EXPECT_EQ(1, app.secoc.last_fv[HC_CAN_ID_CMD_Z_D - HC_CAN_ID_CMD_MODE]);
    EXPECT_EQ(2, app.count.cmds);
    EXPECT_EQ(0, app.count.cmds_forged);
    EXPECT_EQ(0, app.count.cmds_stale);
    EXPECT_EQ(0, app.count.rx_dropped);
    /* 40 more of one ID: the counter wraps twice, the FV goes on (1 + 40) */
    for (int i = 0; i < 40; ++i) {
        f = zd_frame(1.0f + 0.01f * (float)i);
        sign_next(&f);
        EXPECT_EQ(0, hc_app_rx(&app, &f));
    }
    EXPECT_EQ(41, app.secoc.last_fv[HC_CAN_ID_CMD_Z_D - HC_CAN_ID_CMD_MODE]);
    /* the window: 16 ahead of the last accepted FV is accepted (lost frames in between) */
    op_fv[HC_CAN_ID_CMD_Z_D - HC_CAN_ID_CMD_MODE] = 41 + 16;
    f = zd_frame(1.2f);
    EXPECT_EQ(57, sign_next(&f));
    EXPECT_EQ(0, hc_app_rx(&app, &f));
    EXPECT_EQ(57, app.secoc.last_fv[HC_CAN_ID_CMD_Z_D - HC_CAN_ID_CMD_MODE]);
    EXPECT_EQ(43, app.count.cmds);
}

/* Every rejection: the frame's errno, the counter it lands in, nothing else changed. */
static void expect_rejected(const hc_can_frame *f, int err, const char *what)
{
    fp.now_us += 1000;   /* a new millisecond: the failure budget (2 per ms) is not what is tested */
    const hc_app_counters c0 = app.count;
    snapshot();
    const int rc = hc_app_rx(&app, f);
    if (rc != err)
        fail_msg("%s: expected %d, got %d", what, err, rc);
    assert_unchanged(what);
    EXPECT_EQ(c0.cmds, app.count.cmds);
    EXPECT_EQ(c0.rx_dropped + 1, app.count.rx_dropped);
    EXPECT_EQ(c0.cmds_forged + (err == -EACCES), app.count.cmds_forged);
    EXPECT_EQ(c0.cmds_stale + (err == -ESTALE), app.count.cmds_stale);
}

static void test_secoc_forged_rejected(void **state)
{
    (void)state;
    feed(0);
    hc_app_step(&app);
    /* wrong key: ARM from DISABLED would succeed if it got through */
    static const uint8_t other_key[16] = {0x2b, 0x7e, 0x15, 0x16, 0x28, 0xae, 0xd2, 0xa6,
                                          0xab, 0xf7, 0x15, 0x88, 0x09, 0xcf, 0x4f, 0x3d};
    hc_cmac_key wrong;
    hc_cmac_init(&wrong, other_key);
    hc_msg_cmd_mode m = {1, HC_CMD_ARM};
    hc_can_frame f;
    assert_true(hc_can_pack_cmd_mode(&m, &f) > 0);
    assert_int_equal(HC_CAN_LEN_CMD, hc_can_secoc_sign(&wrong, 0, 1, &f));
    expect_rejected(&f, -EACCES, "a command signed with the wrong key");
    EXPECT_EQ(HC_CTRL_DISABLED, app.ctrl.mode);
    /* no MAC at all (what pack alone gives), with a valid CRC */
    assert_true(hc_can_pack_cmd_mode(&m, &f) > 0);
    expect_rejected(&f, -EACCES, "an unsigned command");
    /* every bit of the 24-bit MAC flipped, CRC made valid again so the MAC check decides */
    const hc_can_frame good = mode_frame(HC_CMD_ARM);
    for (int byte = 5; byte < 8; ++byte) {
        for (int bit = 0; bit < 8; ++bit) {
            f = good;
            f.data[byte] ^= (uint8_t)(1u << bit);
            f.data[0] = hc_can_frame_crc(&f);
            expect_rejected(&f, -EACCES, "a flipped MAC bit");
        }
    }
    /* a signed payload altered (ARM -> RUN, and the setpoint value), CRC valid */
    f = good;
    f.data[1] ^= 0x30u;                                   /* cmd 1 -> 2 (bits 12..15) */
    f.data[0] = hc_can_frame_crc(&f);
    expect_rejected(&f, -EACCES, "a changed command under a valid MAC");
    hc_can_frame z = zd_frame(1.5f);
    sign_next(&z);
    z.data[3] ^= 0x01u;
    z.data[0] = hc_can_frame_crc(&z);
    expect_rejected(&z, -EACCES, "a changed setpoint under a valid MAC");
    /* a corrupted frame (CRC wrong) is an E2E error, not an attack: not counted as forged */
    f = good;
    f.data[6] ^= 0x01u;
    expect_rejected(&f, -EBADMSG, "a MAC bit flip without CRC repair");
    /* FV too far ahead of the last accepted one (0 + 17): lost sync, refused as -EACCES */
    op_fv[0] = 17;
    f = mode_frame(HC_CMD_ARM);
    expect_rejected(&f, -EACCES, "an FV 17 ahead");
    EXPECT_EQ(HC_CTRL_DISABLED, app.ctrl.mode);
    /* wrong key 1, unsigned 1, MAC bits 24, changed payload 2, too far ahead 1 */
    EXPECT_EQ(29, app.count.cmds_forged);
    EXPECT_EQ(0, app.count.cmds_stale);
    /* the genuine frame is still good: nothing above moved the receiver */
    EXPECT_EQ(0, hc_app_rx(&app, &good));
    EXPECT_EQ(HC_CTRL_ARMED, app.ctrl.mode);
    EXPECT_EQ(1, app.count.cmds);
}

static void test_secoc_replay_and_stale_rejected(void **state)
{
    (void)state;
    arm_once();
    hc_can_frame f[6];
    for (int i = 0; i < 5; ++i) {                         /* z FVs 1..5 */
        f[i] = zd_frame(1.0f + 0.1f * (float)i);
        sign_next(&f[i]);
        EXPECT_EQ(0, hc_app_rx(&app, &f[i]));
    }
    const hc_can_frame arm = mode_frame(HC_CMD_DISARM);   /* mode FV 2 */
    EXPECT_EQ(0, hc_app_rx(&app, &arm));
    EXPECT_EQ(HC_CTRL_DISABLED, app.ctrl.mode);
    /* the previous frame again, bit for bit */
    expect_rejected(&f[4], -ESTALE, "a replay of the previous frame");
    expect_rejected(&arm, -ESTALE, "a replayed DISARM");
    /* an older frame (FV 2) and a freshly signed command with an old FV (3) */
    expect_rejected(&f[1], -ESTALE, "a replay of FV 2");
    f[5] = zd_frame(1.7f);
    op_fv[HC_CAN_ID_CMD_Z_D - HC_CAN_ID_CMD_MODE] = 3;
    sign_next(&f[5]);
    expect_rejected(&f[5], -ESTALE, "a new frame with the old FV 3");
    /* the ARM of FV 1, captured earlier, replayed after the DISARM: stays DISABLED */
    op_fv[0] = 1;
    const hc_can_frame old_arm = mode_frame(HC_CMD_ARM);
    expect_rejected(&old_arm, -ESTALE, "the old ARM (FV 1)");
    EXPECT_EQ(HC_CTRL_DISABLED, app.ctrl.mode);
    EXPECT_EQ(5, app.count.cmds_stale);
    EXPECT_EQ(0, app.count.cmds_forged);
    /* the next genuine frames of both IDs are accepted */
    op_fv[0] = 3;
    EXPECT_EQ(0, mode_cmd(HC_CMD_ARM));
    f[5] = zd_frame(1.1f);
    op_fv[HC_CAN_ID_CMD_Z_D - HC_CAN_ID_CMD_MODE] = 6;
    sign_next(&f[5]);
    EXPECT_EQ(0, hc_app_rx(&app, &f[5]));
    EXPECT_EQ(HC_CTRL_ARMED, app.ctrl.mode);
}

static void init_with_epoch(uint32_t epoch)
{
    hc_app_config cfg;
    hc_app_config_default(&cfg, &td.d);
    cfg.secoc_key = test_key;
    cfg.boot_epoch = epoch;
    const hc_port port = {&fp, fake_send, fake_time, fake_panic};
    assert_int_equal(0, hc_app_init(&app, &cfg, &port));
    feed(0);
    hc_app_step(&app);
}

/* A restart: the epochs come from a simulated two-slot store (hc_boot_epoch_start), as a
 * platform does. Frames recorded in boot 1 (ARM, a setpoint) are refused in boot 2 as forged
 * and change nothing; the operator that learns epoch 2 from CMD_FV commands again from FV 1. */
static void test_boot_epoch_replay_across_restart(void **state)
{
    (void)state;
    uint8_t slots[2][HC_BOOT_EPOCH_REC_LEN];
    memset(slots, 0, sizeof slots);
    hc_boot_epoch_start_result r;
    assert_int_equal(0, hc_boot_epoch_start(slots[0], slots[1], &r));
    memcpy(slots[r.write_slot], r.record, HC_BOOT_EPOCH_REC_LEN);
    EXPECT_EQ(1, r.epoch);
    init_with_epoch(r.epoch);
    op_epoch = r.epoch;
    const hc_can_frame arm = mode_frame(HC_CMD_ARM);
    hc_can_frame z = zd_frame(0.9f);
    sign_next(&z);
    EXPECT_EQ(0, hc_app_rx(&app, &arm));
    EXPECT_EQ(0, hc_app_rx(&app, &z));
    EXPECT_EQ(HC_CTRL_ARMED, app.ctrl.mode);

    assert_int_equal(0, hc_boot_epoch_start(slots[0], slots[1], &r));   /* the restart */
    memcpy(slots[r.write_slot], r.record, HC_BOOT_EPOCH_REC_LEN);
    EXPECT_EQ(2, r.epoch);
    init_with_epoch(r.epoch);
    expect_rejected(&arm, -EACCES, "ARM of the previous boot");
    expect_rejected(&z, -EACCES, "setpoint of the previous boot");
    EXPECT_EQ(HC_CTRL_DISABLED, app.ctrl.mode);
    for (unsigned i = 0; i < HC_SECOC_N_IDS; ++i)
        EXPECT_EQ(0, app.secoc.last_fv[i]);
    /* the first CMD_FV after the start is the epoch report */
    fp.now_us += 100000;
    hc_app_idle(&app);
    const hc_can_frame *f = last_tx(HC_CAN_ID_CMD_FV);
    assert_non_null(f);
    hc_msg_cmd_fv v;
    assert_int_equal(0, hc_can_unpack_cmd_fv(f, &v));
    EXPECT_EQ(HC_CMD_FV_EPOCH, v.cmd_index);
    EXPECT_EQ(2, v.last_fv);
    op_epoch = v.last_fv;
    for (unsigned i = 0; i < HC_SECOC_N_IDS; ++i)
        op_fv[i] = 1;
    fp.now_us += 1000;
    EXPECT_EQ(0, mode_cmd(HC_CMD_ARM));
    EXPECT_EQ(HC_CTRL_ARMED, app.ctrl.mode);
}

/* A CMD_FV frame on the bus is another node's (the controller does not receive its own): it is
 * dropped, counted and latches the SECURITY event, and changes nothing else. */
static void test_foreign_cmd_fv_is_an_attack(void **state)
{
    (void)state;
    feed(0);
    hc_app_step(&app);
    hc_msg_cmd_fv v = {0, HC_CMD_FV_EPOCH, 99u, 0, 0, 0};
    hc_can_frame f;
    assert_int_equal(8, hc_can_pack_cmd_fv(&v, &f));
    snapshot();
    EXPECT_EQ(0, app.budget.security_event);
    EXPECT_EQ(-EACCES, hc_app_rx(&app, &f));
    assert_unchanged("a foreign CMD_FV");
    EXPECT_EQ(1, app.count.cmd_fv_forged);
    EXPECT_EQ(1, app.budget.security_event);
    EXPECT_EQ(0, app.secoc.epoch);
    assert_int_equal(8, hc_can_secoc_sign_report(&op_key, &f));   /* even correctly signed */
    EXPECT_EQ(-EACCES, hc_app_rx(&app, &f));
    EXPECT_EQ(2, app.count.cmd_fv_forged);
    fp.now_us += 100000;
    hc_app_idle(&app);
    hc_msg_security s;
    assert_int_equal(0, hc_can_unpack_security(last_tx(HC_CAN_ID_SECURITY), &s));
    EXPECT_EQ(1, s.event);
}

/* No trusted epoch (a corrupt or used-up store): every command is refused unverified, counted
 * in cmds_no_epoch, not an attack (no budget failure, no SECURITY event); the epoch report
 * says so. */
static void test_boot_epoch_none_refuses_all(void **state)
{
    (void)state;
    init_with_epoch(HC_BOOT_EPOCH_NONE);
    op_epoch = HC_BOOT_EPOCH_NONE;   /* even a frame signed for it */
    for (int i = 0; i < 20; ++i) {
        fp.now_us += 1000;
        const hc_can_frame f = mode_frame(HC_CMD_ARM);
        EXPECT_EQ(-ESTALE, hc_app_rx(&app, &f));
    }
    EXPECT_EQ(20, app.count.cmds_no_epoch);
    EXPECT_EQ(0, app.count.cmds_forged + app.count.cmds_stale + app.count.cmds);
    EXPECT_EQ(0, app.budget.security_event);
    EXPECT_EQ(0, app.budget.lockouts);
    EXPECT_EQ(HC_CTRL_DISABLED, app.ctrl.mode);
    fp.now_us += 100000;
    hc_app_idle(&app);
    hc_msg_cmd_fv v;
    assert_int_equal(0, hc_can_unpack_cmd_fv(last_tx(HC_CAN_ID_CMD_FV), &v));
    EXPECT_EQ(HC_CMD_FV_EPOCH, v.cmd_index);
    EXPECT_EQ(HC_CMD_FV_NO_EPOCH, v.last_fv);
}

/* Resynchronisation after a controller reboot with a floor: FVs of an earlier session (<= the
 * floor) are refused, the operator continues at floor + 1. */
static void test_secoc_floor(void **state)
{
    (void)state;
    hc_app_config cfg;
    hc_app_config_default(&cfg, &td.d);
    cfg.secoc_key = test_key;
    cfg.secoc_fv_floor = 1000;
    const hc_port port = {&fp, fake_send, fake_time, fake_panic};
    assert_int_equal(0, hc_app_init(&app, &cfg, &port));
    feed(0);
    hc_app_step(&app);
    for (unsigned i = 0; i < HC_SECOC_N_IDS; ++i)
        EXPECT_EQ(1000, app.secoc.last_fv[i]);
    op_fv[0] = 1000;                                      /* = the floor: stale */
    hc_can_frame f = mode_frame(HC_CMD_ARM);
    expect_rejected(&f, -ESTALE, "FV = floor");
    op_fv[0] = 5;                                         /* an old session's FV */
    f = mode_frame(HC_CMD_ARM);
    assert_true(hc_app_rx(&app, &f) < 0);
    EXPECT_EQ(HC_CTRL_DISABLED, app.ctrl.mode);
    op_fv[0] = 1001;
    fp.now_us += 1000;                                    /* a fresh failure budget */
    EXPECT_EQ(0, mode_cmd(HC_CMD_ARM));
    EXPECT_EQ(HC_CTRL_ARMED, app.ctrl.mode);
}

/* A flood of forged commands: at most 2 failed verifications per millisecond; the rest of that
 * millisecond's command frames are dropped unverified (-EBUSY), a genuine one included, and
 * counted; the next millisecond verifies again. Genuine commands do not use the budget. */
static void test_secoc_flood_throttled(void **state)
{
    (void)state;
    feed(0);
    hc_app_step(&app);
    fp.now_us += 5000;
    hc_msg_cmd_mode m = {1, HC_CMD_ARM};
    hc_can_frame forged;
    assert_true(hc_can_pack_cmd_mode(&m, &forged) > 0);
    for (int i = 0; i < 4; ++i) {                         /* genuine ones: no budget used */
        hc_can_frame z = zd_frame(1.0f);
        sign_next(&z);
        EXPECT_EQ(0, hc_app_rx(&app, &z));
    }
    snapshot();
    EXPECT_EQ(-EACCES, hc_app_rx(&app, &forged));
    EXPECT_EQ(-EACCES, hc_app_rx(&app, &forged));
    for (int i = 0; i < 100; ++i)
        EXPECT_EQ(-EBUSY, hc_app_rx(&app, &forged));
    const hc_can_frame good = mode_frame(HC_CMD_ARM);
    EXPECT_EQ(-EBUSY, hc_app_rx(&app, &good));            /* the flood denies service... */
    assert_unchanged("a throttled flood");
    EXPECT_EQ(2, app.count.cmds_forged);
    EXPECT_EQ(101, app.count.cmds_throttled);
    EXPECT_EQ(2 + 101, app.count.rx_dropped);
    fp.now_us += 999;                                     /* still the same millisecond */
    EXPECT_EQ(-EBUSY, hc_app_rx(&app, &good));
    fp.now_us += 1;                                       /* ...for the rest of that millisecond */
    EXPECT_EQ(0, hc_app_rx(&app, &good));
    EXPECT_EQ(HC_CTRL_ARMED, app.ctrl.mode);
    /* 0 = no limit */
    hc_app_config cfg;
    hc_app_config_default(&cfg, &td.d);
    EXPECT_EQ(2, cfg.max_cmd_failures_per_ms);
    cfg.secoc_key = test_key;
    cfg.max_cmd_failures_per_ms = 0;
    cfg.cmd_budget.max_failures_per_id = 1000;            /* the lockout is not what is tested */
    cfg.cmd_budget.max_failures_total = 1000;
    const hc_port port = {&fp, fake_send, fake_time, fake_panic};
    assert_int_equal(0, hc_app_init(&app, &cfg, &port));
    for (int i = 0; i < 50; ++i)
        EXPECT_EQ(-EACCES, hc_app_rx(&app, &forged));
    EXPECT_EQ(0, app.count.cmds_throttled);
}

/* Resynchronisation of a restarted operator: the CMD_FV frames after the heartbeats report the
 * last accepted FV of each command ID in turn (and the rejection counts); an operator that lost
 * its counters sends last_fv + 1 and is accepted. */
static void test_secoc_fv_report_resync(void **state)
{
    (void)state;
    arm_once();                                           /* mode FV 1 */
    for (int i = 0; i < 7; ++i) {                         /* z FVs 1..7 */
        hc_can_frame z = zd_frame(1.0f);
        sign_next(&z);
        EXPECT_EQ(0, hc_app_rx(&app, &z));
    }
    hc_can_frame replay = zd_frame(1.0f);                 /* a stale one (FV 7 again) */
    op_fv[HC_CAN_ID_CMD_Z_D - HC_CAN_ID_CMD_MODE] = 7;
    sign_next(&replay);
    EXPECT_EQ(-ESTALE, hc_app_rx(&app, &replay));
    hc_msg_cmd_mode m = {2, HC_CMD_RUN};                  /* and a forged one */
    hc_can_frame forged;
    assert_true(hc_can_pack_cmd_mode(&m, &forged) > 0);
    EXPECT_EQ(-EACCES, hc_app_rx(&app, &forged));
    uint32_t seen[HC_CMD_FV_N_REPORTS];
    for (unsigned i = 0; i < HC_CMD_FV_N_REPORTS; ++i) {  /* 7 heartbeats: epoch, counts, IDs */
        fp.now_us += 100000;
        hc_app_idle(&app);
        const hc_can_frame *f = last_tx(HC_CAN_ID_CMD_FV);
        assert_non_null(f);
        EXPECT_EQ(0, hc_can_secoc_verify_report(&op_key, f));   /* signed with the key */
        hc_msg_cmd_fv v;
        assert_int_equal(0, hc_can_unpack_cmd_fv(f, &v));
        EXPECT_EQ(i == 0 ? HC_CMD_FV_EPOCH : i == 1 ? HC_CMD_FV_REJECTIONS : i - 2, v.cmd_index);
        EXPECT_EQ(i == 1, v.forged);
        EXPECT_EQ(i == 1, v.stale);
        seen[v.cmd_index] = v.last_fv;
    }
    EXPECT_EQ(0, seen[HC_CMD_FV_EPOCH]);                  /* the store-less default epoch */
    EXPECT_EQ(1, seen[0]);
    EXPECT_EQ(0, seen[HC_CAN_ID_CMD_X_D - HC_CAN_ID_CMD_MODE]);
    EXPECT_EQ(7, seen[HC_CAN_ID_CMD_Z_D - HC_CAN_ID_CMD_MODE]);
    /* the operator restarts with its counters lost: it resumes at the reported FV + 1 */
    for (unsigned i = 0; i < HC_SECOC_N_IDS; ++i)
        op_fv[i] = seen[i] + 1;
    EXPECT_EQ(0, mode_cmd(HC_CMD_RUN));
    EXPECT_EQ(HC_CTRL_RUNNING, app.ctrl.mode);
    hc_can_frame z = zd_frame(1.2f);
    EXPECT_EQ(8, sign_next(&z));
    EXPECT_EQ(0, hc_app_rx(&app, &z));
}

static hc_msg_security last_security(void)
{
    hc_msg_security s;
    const hc_can_frame *f = last_tx(HC_CAN_ID_SECURITY);
    assert_non_null(f);
    assert_int_equal(0, hc_can_unpack_security(f, &s));
    return s;
}

/* The verification budget with its defaults (hc_cmd_budget.h): the 8th failed verification
 * locks every command ID for 1 s; during it commands, a genuine one included, are dropped
 * unverified (-EPERM) and change nothing; SECURITY reports the latched event and the lockout;
 * the lockout ends by itself; an authenticated CLEAR_FAULT then clears the event. */
static void test_secoc_lockout(void **state)
{
    (void)state;
    hc_app_config cfg;
    hc_app_config_default(&cfg, &td.d);
    cfg.secoc_key = test_key;
    const hc_port port = {&fp, fake_send, fake_time, fake_panic};
    assert_int_equal(0, hc_app_init(&app, &cfg, &port));
    arm_once();
    fp.now_us += 100000;
    hc_app_idle(&app);
    hc_msg_security s = last_security();
    EXPECT_EQ(0, s.event);
    EXPECT_EQ(0, s.locked);
    hc_can_frame forged[HC_SECOC_N_IDS];
    for (unsigned i = 0; i < HC_SECOC_N_IDS; ++i) {       /* one forged frame per ID, no MAC */
        hc_msg_cmd_force m = {1, -50.0f, 0.0f};
        hc_msg_cmd_pos p = {1, 0.0f, 0.0f};
        if (i == 0) {
            hc_msg_cmd_mode c = {1, HC_CMD_RUN};
            assert_true(hc_can_pack_cmd_mode(&c, &forged[i]) > 0);
        } else if (i < 3) {
            assert_true(hc_can_pack_cmd_pos(HC_CAN_ID_CMD_MODE + i, &p, &forged[i]) > 0);
        } else {
            assert_true(hc_can_pack_cmd_force(HC_CAN_ID_CMD_MODE + i, &m, &forged[i]) > 0);
        }
    }
    snapshot();
    for (int k = 0; k < 8; ++k) {
        fp.now_us += 1000;                                /* past the per-ms CPU bound */
        EXPECT_EQ(-EACCES, hc_app_rx(&app, &forged[k % HC_SECOC_N_IDS]));
    }
    EXPECT_EQ(1, app.budget.security_event);
    for (int k = 0; k < 100; ++k) {
        fp.now_us += 1000;
        EXPECT_EQ(-EPERM, hc_app_rx(&app, &forged[k % HC_SECOC_N_IDS]));
    }
    hc_can_frame good = mode_frame(HC_CMD_RUN);           /* mode FV 2 */
    EXPECT_EQ(-EPERM, hc_app_rx(&app, &good));            /* locked out too: not verified */
    assert_unchanged("commands in a lockout");
    EXPECT_EQ(8, app.count.cmds_forged);
    EXPECT_EQ(101, app.count.cmds_locked);
    fp.now_us += 100000;
    hc_app_idle(&app);
    s = last_security();
    EXPECT_EQ(1, s.event);
    EXPECT_EQ(1u << HC_CMD_BUDGET_ALL, s.locked);
    EXPECT_EQ(1, s.lockouts);
    EXPECT_EQ(8, s.forged);
    EXPECT_EQ(101, s.locked_out);
    /* the lockout began at the 8th failure, 200 ms ago: 1 s after it, the same frame passes */
    fp.now_us += 1000000 - 200000 - 1;
    EXPECT_EQ(-EPERM, hc_app_rx(&app, &good));
    fp.now_us += 1;
    EXPECT_EQ(0, hc_app_rx(&app, &good));
    EXPECT_EQ(HC_CTRL_RUNNING, app.ctrl.mode);
    EXPECT_EQ(1, app.budget.security_event);             /* still latched */
    EXPECT_EQ(-EPERM, mode_cmd(HC_CMD_CLEAR_FAULT));       /* the core: nothing to clear */
    EXPECT_EQ(0, app.budget.security_event);             /* but the event is acknowledged */
    fp.now_us += 100000;
    hc_app_idle(&app);
    s = last_security();
    EXPECT_EQ(0, s.event);
    EXPECT_EQ(0, s.locked);
}

static void test_init_rejects(void **state)
{
    (void)state;
    hc_app a;
    hc_app_config cfg;
    hc_app_config_default(&cfg, &td.d);
    const hc_port port = {&fp, fake_send, fake_time, fake_panic};
    EXPECT_EQ(-EINVAL, hc_app_init(&a, &cfg, &port));   /* no command key: refused */
    cfg.secoc_key = test_key;
    const hc_port nosend = {&fp, NULL, fake_time, fake_panic};
    EXPECT_EQ(-EINVAL, hc_app_init(&a, &cfg, &nosend));
    cfg.telem_div = 0;
    EXPECT_EQ(-EINVAL, hc_app_init(&a, &cfg, &port));
    hc_app_config_default(&cfg, NULL);
    EXPECT_EQ(-EINVAL, hc_app_init(&a, &cfg, &port));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_step_echo_and_modes, setup),
        cmocka_unit_test_setup(test_setpoint_frames, setup),
        cmocka_unit_test_setup(test_bad_frames_dropped, setup),
        cmocka_unit_test_setup(test_lost_steps, setup),
        cmocka_unit_test_setup(test_heartbeat_and_telemetry, setup),
        cmocka_unit_test_setup(test_secoc_genuine_accepted, setup),
        cmocka_unit_test_setup(test_secoc_forged_rejected, setup),
        cmocka_unit_test_setup(test_secoc_replay_and_stale_rejected, setup),
        cmocka_unit_test_setup(test_boot_epoch_replay_across_restart, setup),
        cmocka_unit_test_setup(test_boot_epoch_none_refuses_all, setup),
        cmocka_unit_test_setup(test_foreign_cmd_fv_is_an_attack, setup),
        cmocka_unit_test_setup(test_secoc_floor, setup),
        cmocka_unit_test_setup(test_secoc_fv_report_resync, setup),
        cmocka_unit_test_setup(test_secoc_flood_throttled, setup),
        cmocka_unit_test_setup(test_secoc_lockout, setup),
        cmocka_unit_test_setup(test_init_rejects, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
