/* test_can2lcm.c: the can2lcm tool on a candump log this test writes with can/linux's candump
 * formatter from frames packed with can/proto (known physical values), publishing into an LCM
 * log through LCM's file:// provider. Expected: one HC_CONTROLLER message per torque frame
 * stamped with the frame's log time and carrying its values, one HC_BUS per millisecond of
 * bus time plus the final one, bad lines reported with their line numbers and a non-zero exit. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmocka.h>
#include <lcm/eventlog.h>

#include "hc_candump.h"
#include "hc_spawn.h"
#include "hc_telem.h"

#define T0_US 1700000000000000LL
#define STEPS 50

/* Writes STEPS control steps (sensor pair at +0.05 ms, torque at +0.4 ms, telemetry pos at
 * step 10) and optionally a malformed line after line 20 and an extended-ID line. */
static void write_log(const char *path, int with_bad_lines)
{
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    int line = 0;
    char buf[HC_CANDUMP_LINE_MAX];
    for (int k = 0; k < STEPS; k++) {
        int64_t t_ns = (T0_US + 1000LL * k) * 1000;
        hc_can_frame f[2];
        hc_msg_sensor_a a = {(uint8_t)(k & 15), {1.0f, -2.0f}, {0.0f, -10.0f}};
        hc_msg_sensor_b b = {(uint8_t)(k & 15), {0.0f, 0.0f}};
        assert_int_equal(hc_can_pack_sensor(&a, &b, f), 2);
        for (int i = 0; i < 2; i++) {
            assert_true(hc_candump_format(buf, sizeof buf, t_ns + 50000, "vcan0", &f[i]) > 0);
            fputs(buf, fp);
            line++;
        }
        hc_msg_torque tq = {(uint8_t)(k & 15), (uint8_t)(k & 15), 2, k == 7, 0,
                            {0.5f + 0.005f * (float)k, -1.0f}};
        assert_true(hc_can_pack_torque(&tq, &f[0]) > 0);
        assert_true(hc_candump_format(buf, sizeof buf, t_ns + 400000, "vcan0", &f[0]) > 0);
        fputs(buf, fp);
        line++;
        if (k == 10) {
            hc_msg_telem_pos p = {0, {0.001f, -0.002f}};
            assert_true(hc_can_pack_telem_pos(&p, &f[0]) > 0);
            assert_true(hc_candump_format(buf, sizeof buf, t_ns + 500000, "vcan0", &f[0]) > 0);
            fputs(buf, fp);
            line++;
        }
        if (with_bad_lines && line == 21) {
            fputs("(1700000000.020600) vcan0 12#GG\n", fp);   /* line 22 */
            fputs("(1700000000.020700) vcan0 12345678#00\n", fp); /* line 23: extended ID */
            line += 2;
        }
    }
    fclose(fp);
}

typedef struct got {
    int n_ctl, n_bus;
    hinfcontact_controller_t ctl[STEPS];
    hinfcontact_bus_t last_bus;
    int64_t first_bus_utime;
} got;

static void read_lcm_log(const char *path, got *g)
{
    memset(g, 0, sizeof *g);
    lcm_eventlog_t *log = lcm_eventlog_create(path, "r");
    assert_non_null(log);
    lcm_eventlog_event_t *ev;
    while ((ev = lcm_eventlog_read_next_event(log)) != NULL) {
        if (strcmp(ev->channel, HC_TELEM_CHANNEL_CONTROLLER) == 0) {
            assert_true(g->n_ctl < STEPS);
            assert_int_equal(hinfcontact_controller_t_decode(ev->data, 0, ev->datalen,
                                                             &g->ctl[g->n_ctl]), ev->datalen);
            g->n_ctl++;
        } else if (strcmp(ev->channel, HC_TELEM_CHANNEL_BUS) == 0) {
            assert_int_equal(hinfcontact_bus_t_decode(ev->data, 0, ev->datalen, &g->last_bus),
                             ev->datalen);
            if (g->n_bus == 0) g->first_bus_utime = g->last_bus.utime;
            assert_int_equal(g->last_bus.seq, g->n_bus);
            g->n_bus++;
        } else {
            fail_msg("unexpected channel %s", ev->channel);
        }
        lcm_eventlog_free_event(ev);
    }
    lcm_eventlog_destroy(log);
}

/* The tool through can/linux's hc_spawn (argv, no shell): its exit status. */
static int run_tool(const char *log, const char *lcm_log, const char *err_path)
{
    char url[1024];
    snprintf(url, sizeof url, "file://%s?mode=w", lcm_log);
    const char *argv[] = {CAN2LCM, log, "--lcm-url", url, NULL};
    return hc_spawn_wait(argv, NULL, err_path);
}

static char *slurp(const char *path)
{
    FILE *fp = fopen(path, "r");
    assert_non_null(fp);
    static char buf[8192];
    size_t n = fread(buf, 1, sizeof buf - 1, fp);
    buf[n] = 0;
    fclose(fp);
    return buf;
}

/* A file name of this process: the suite may run twice at once (the normal and the sanitized
 * tree), so fixed names in /tmp would collide. */
static void tmp_name(char buf[64], const char *ext)
{
    snprintf(buf, 64, "/tmp/hc_can2lcm_test_%ld.%s", (long)getpid(), ext);
}

static void clean_log_gives_the_expected_messages(void **state)
{
    (void)state;
    char log[64], out[64], err[64];
    tmp_name(log, "log"); tmp_name(out, "lcm"); tmp_name(err, "err");
    write_log(log, 0);
    assert_int_equal(run_tool(log, out, err), 0);
    got g;
    read_lcm_log(out, &g);
    assert_int_equal(g.n_ctl, STEPS);
    for (int k = 0; k < STEPS; k++) {
        const hinfcontact_controller_t *c = &g.ctl[k];
        assert_int_equal(c->utime, T0_US + 1000LL * k + 400);
        assert_int_equal(c->seq, k);
        assert_int_equal(c->torque_frames, k + 1);
        assert_int_equal(c->echo_seq, k & 15);
        assert_true(fabs(c->tau_nm[0] - (0.5 + 0.005 * k)) < 1e-4);
        assert_true(c->tau_nm[1] == -1.0);
        assert_int_equal(c->saturated, k == 7);
        /* the telemetry frame of step 10 follows its torque frame: seen from step 11 on */
        assert_int_equal(c->telemetry_frames, k > 10 ? 1 : 0);
        if (k > 10) {
            assert_true(fabs(c->x_e_m[0] - 0.001) < 1e-6);
            assert_true(fabs(c->x_e_m[1] + 0.002) < 1e-6);
        }
    }
    /* Bus periods end at t0 + m ms (t0 = the first frame, +50 us); frames run to step 49 +
     * 0.4 ms, so 49 periods end inside the log, plus the final message at the last frame. */
    assert_int_equal(g.n_bus, 50);
    assert_int_equal(g.first_bus_utime, T0_US + 50 + 1000);
    assert_int_equal(g.last_bus.utime, T0_US + 49000 + 400);
    assert_int_equal(g.last_bus.n_ids, 4); /* sensor x2, torque, telemetry pos */
    assert_int_equal(g.last_bus.frames[0], STEPS);
    assert_int_equal(g.last_bus.frames[3], 1);
    assert_int_equal(g.last_bus.late, 0);
    assert_int_equal(g.last_bus.bad_frames, 0);
    /* shorter than the 100 ms window: the rate is over the 49.35 ms since the first frame */
    assert_true(g.last_bus.window_s == 0.04935);
    assert_true(fabs(g.last_bus.frames_per_s[2] - 50.0 / 0.04935) < 1e-9);
    const char *e = slurp(err);
    assert_non_null(strstr(e, "telemetry: HC_CONTROLLER 50 published, 0 failed"));
    assert_non_null(strstr(e, "0x020 TORQUE"));
    unlink(log); unlink(out); unlink(err);
}

static void bad_lines_are_reported_by_number(void **state)
{
    (void)state;
    char log[64], out[64], err[64];
    tmp_name(log, "2.log"); tmp_name(out, "2.lcm"); tmp_name(err, "2.err");
    write_log(log, 1);
    assert_int_equal(run_tool(log, out, err), 1);
    const char *e = slurp(err);
    char want[128];
    snprintf(want, sizeof want, "%s:22: malformed candump line; line skipped", log);
    if (!strstr(e, want)) fail_msg("expected '%s' in:\n%s", want, e);
    snprintf(want, sizeof want, "%s:23: a frame this bus does not carry", log);
    if (!strstr(e, want)) fail_msg("expected '%s' in:\n%s", want, e);
    assert_non_null(strstr(e, "2 bad lines"));
    got g;
    read_lcm_log(out, &g);
    assert_int_equal(g.n_ctl, STEPS); /* the good lines are all converted */
    unlink(log); unlink(out); unlink(err);
}

static void usage_and_missing_inputs(void **state)
{
    (void)state;
    const char *err = "/tmp/hc_can2lcm_usage.err";
    const char *none[] = {CAN2LCM, NULL};
    assert_int_equal(hc_spawn_wait(none, "/dev/null", "/dev/null"), 2);
    const char *missing[] = {CAN2LCM, "/nonexistent.log", "--lcm-url", "memq://", NULL};
    assert_int_equal(hc_spawn_wait(missing, "/dev/null", "/dev/null"), 1);
    /* No CAN in this kernel, or no such interface: a clear error, exit 1. */
    const char *noif[] = {CAN2LCM, "--if", "nosuchcan0", "--lcm-url", "memq://", NULL};
    assert_int_equal(hc_spawn_wait(noif, "/dev/null", err), 1);
    const char *e = slurp(err);
    if (!strstr(e, "no CAN interface nosuchcan0") && !strstr(e, "cannot open"))
        fail_msg("expected 'no CAN interface nosuchcan0' or 'cannot open' in:\n%s", e);
    unlink(err);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(clean_log_gives_the_expected_messages),
        cmocka_unit_test(bad_lines_are_reported_by_number),
        cmocka_unit_test(usage_and_missing_inputs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
