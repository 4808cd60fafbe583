/* fw_linux.c: the Linux (HIL) platform: the portable core and glue over a SocketCAN link.
 *
 *   fw-linux --if vcan0 [--lockstep | --realtime] [--period-us 1000] [--design NAME]
 *            [--auto-run] [--target X,Z,FX,FZ [--ramp-s S]] [--max-steps N] [--fv-floor N]
 *            [--lockstep-miss-ms MS] [--epoch-file PATH]
 *
 * Lockstep (default): one control step per complete sensor step (both sensor frames with the same
 * counter), answered at once by the torque frame echoing that counter. Deterministic; never
 * reads the clock for control (heartbeats while waiting use it), except the plant watchdog:
 * while not DISABLED, max_missed_steps + 1 (3) periods of --lockstep-miss-ms (default 1000 ms)
 * of wall time without a complete sensor step latch HC_FAULT_SENSOR_TIMEOUT and run one step
 * without data, whose torque frame carries the hold output (then one more each period). The
 * periods before that change nothing, so a slow plant (a stalled VM) leaves the loop
 * deterministic; lost steps the plant's counter shows are the core's business (counter gaps).
 * Lockstep has no time base but that counter, which cannot show outages of 16 steps or of
 * 8..15 (the E2E window refuses them as stale): the watchdog catches those
 * (hostsim/faults/README.md). Realtime: a step every period
 * at absolute deadlines (clock_nanosleep TIMER_ABSTIME on CLOCK_MONOTONIC), with whatever
 * sample has arrived; SCHED_FIFO and mlockall when permitted (it says so when not); overruns
 * (a step finishing after its period) and late samples (more than one complete sample in one
 * period) are counted; 10 consecutive overruns latch HC_FAULT_OVERRUN. On exit it prints the
 * timing of the loop (fw_rt_stats.h): the step period error |w_k - w_k-1 - period| of the
 * wake-up times w_k, the wake lateness w_k - deadline_k, and the compute time (sample read
 * to torque sent), each p50/p99/max in us:
 *   fw-linux: timing period_err_us p50 A p99 B max C wake_late_us p50 ... compute_us ... n N
 *   (one decimal each: a percentile is a 1 us bin edge clamped to the exact maximum)
 * Operator commands are authenticated with the build-time key (hc_secoc_key.h); --fv-floor N
 * makes command freshness values <= N stale from the start (default 0: fresh start). Every start
 * takes the next boot epoch from --epoch-file (epoch_file.h; default $HC_STATE_DIR/boot_epoch or
 * ~/.local/state/hinfcontact/boot_epoch), written durably before the first frame is read, so a
 * command signed before a restart is refused after it. A corrupt or used-up epoch file is
 * reported on stderr and every command of the run is refused; a file system error exits 1.
 * SIGINT/SIGTERM end the loop; the counters are printed to stdout. Errors go to stderr with a
 * non-zero exit: a missing interface is "no CAN interface NAME".
 */
#define _GNU_SOURCE
#include <errno.h>
#include <getopt.h>
#include <inttypes.h>
#include <math.h>
#include <sched.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>

#include "hc_app.h"
#include "hc_can_link.h"
#include "hc_cli.h"
#include "hc_design_registry.h"
#include "hc_secoc_key.h"
#include "epoch_file.h"
#include "fw_rt_stats.h"

typedef struct fw_opts {
    const char *ifname;
    int fd;                 /* --fd: adopt an open socket (tests); -1: open ifname */
    int realtime;
    long period_us;         /* 0: the design's ts */
    const char *design;
    int auto_run;
    int have_target;
    float target[4];        /* x, z, fx, fz */
    float ramp_s;
    long max_steps;         /* 0: unlimited */
    long miss_ms;           /* lockstep plant watchdog period; 0: off */
    long fv_floor;          /* --fv-floor: command FVs <= this are stale from the start */
    const char *epoch_file; /* --epoch-file; NULL: epoch_file_default_path */
} fw_opts;

static volatile sig_atomic_t g_stop;   /* platform code: the one signal flag */

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

static uint64_t now_us(void *ctx)
{
    (void)ctx;
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

static int link_send(void *ctx, const hc_can_frame *f)
{
    return hc_can_link_send(ctx, f);
}

static void die(void *ctx, const char *why)
{
    (void)ctx;
    fprintf(stderr, "fw-linux: fatal: %s\n", why);
    exit(2);
}

static void usage(FILE *to)
{
    fprintf(to,
            "usage: fw-linux --if IFNAME [--lockstep | --realtime] [--period-us US] [--design NAME]\n"
            "                [--auto-run] [--target X,Z,FX,FZ] [--ramp-s S] [--max-steps N]\n"
            "                [--lockstep-miss-ms MS] [--fv-floor N] [--epoch-file PATH]\n"
            "                [--list-designs] [--version]\n"
            "  --lockstep     one step per complete sensor step (default; deterministic)\n"
            "  --realtime     a step every period at absolute deadlines\n"
            "  --period-us    step period (default: the design's ts; must equal it)\n"
            "  --design       compensator to run (default lee_yae_example)\n"
            "  --auto-run     arm and run without operator frames (faults still latch)\n"
            "  --target       setpoint x_d, z_d (m), f_d x, z (N), ramped over --ramp-s (2 s)\n"
            "  --max-steps    stop after N control steps\n"
            "  --lockstep-miss-ms  lockstep: a step without data after MS ms without a sensor\n"
            "                 step while armed or running (default 1000; 0: off)\n"
            "  --fv-floor     operator commands with a freshness value <= N are stale (default 0:\n"
            "                 fresh start; set it above every FV of earlier sessions)\n"
            "  --epoch-file   the boot epoch store (default $HC_STATE_DIR/boot_epoch, else\n"
            "                 ~/.local/state/hinfcontact/boot_epoch)\n");
}

static void list_designs(FILE *to)
{
    for (unsigned i = 0; i < hc_design_registry_n; ++i)
        fprintf(to, "%s (nx %u, ts %g s)\n", hc_design_registry[i].name,
                (unsigned)hc_design_registry[i].design->nx,
                (double)hc_design_registry[i].design->ts_s);
}

static const hc_design *find_design(const char *name)
{
    for (unsigned i = 0; i < hc_design_registry_n; ++i)
        if (strcmp(hc_design_registry[i].name, name) == 0)
            return hc_design_registry[i].design;
    return NULL;
}

static int parse_long(const char *s, long lo, long hi, long *out)
{
    char *end;
    errno = 0;
    const long v = strtol(s, &end, 10);
    if (errno != 0 || end == s || *end != '\0' || v < lo || v > hi)
        return -EINVAL;
    *out = v;
    return 0;
}

/* 0 to run, 1 to exit 0 (help), -1 to exit 2 (usage error, message printed) */
static int parse_args(int argc, char **argv, fw_opts *o)
{
    static const struct option longopts[] = {
        {"if", required_argument, 0, 'i'},        {"fd", required_argument, 0, 'F'},
        {"lockstep", no_argument, 0, 'l'},        {"realtime", no_argument, 0, 'r'},
        {"period-us", required_argument, 0, 'p'}, {"design", required_argument, 0, 'd'},
        {"auto-run", no_argument, 0, 'a'},        {"target", required_argument, 0, 't'},
        {"ramp-s", required_argument, 0, 'R'},    {"max-steps", required_argument, 0, 'm'},
        {"list-designs", no_argument, 0, 'L'},    {"help", no_argument, 0, 'h'},
        {"lockstep-miss-ms", required_argument, 0, 'M'}, {"fv-floor", required_argument, 0, 'V'},
        {"version", no_argument, 0, 'v'}, {"epoch-file", required_argument, 0, 'E'},
        {0, 0, 0, 0}};
    *o = (fw_opts){NULL, -1, 0, 0, "lee_yae_example", 0, 0, {0, 0, 0, 0}, 2.0f, 0, 1000, 0, NULL};
    int c, modes = 0;
    long v;
    while ((c = getopt_long(argc, argv, "", longopts, NULL)) != -1) {
        switch (c) {
        case 'i': o->ifname = optarg; break;
        case 'F':
            if (parse_long(optarg, 0, 1 << 20, &v) < 0) goto bad_value;
            o->fd = (int)v;
            break;
        case 'l': o->realtime = 0; modes |= 1; break;
        case 'r': o->realtime = 1; modes |= 2; break;
        case 'p':
            if (parse_long(optarg, 50, 1000000, &v) < 0) goto bad_value;
            o->period_us = v;
            break;
        case 'd': o->design = optarg; break;
        case 'a': o->auto_run = 1; break;
        case 't': {
            char tail;
            if (sscanf(optarg, "%f,%f,%f,%f%c", &o->target[0], &o->target[1], &o->target[2],
                       &o->target[3], &tail) != 4)
                goto bad_value;
            o->have_target = 1;
            break;
        }
        case 'R': {
            char *end;
            o->ramp_s = strtof(optarg, &end);
            if (end == optarg || *end != '\0' || !isfinite(o->ramp_s)) goto bad_value;
            break;
        }
        case 'm':
            if (parse_long(optarg, 1, 2000000000L, &v) < 0) goto bad_value;
            o->max_steps = v;
            break;
        case 'M':
            if (parse_long(optarg, 0, 600000, &v) < 0) goto bad_value;
            o->miss_ms = v;
            break;
        case 'V':
            if (parse_long(optarg, 0, 0x7fffffffL, &v) < 0) goto bad_value;
            o->fv_floor = v;
            break;
        case 'E': o->epoch_file = optarg; break;
        case 'L': list_designs(stdout); return 1;
        case 'h': usage(stdout); return 1;
        case 'v': printf("fw-linux %s\n", hc_cli_version()); return 1;
        default: usage(stderr); return -1;
        }
        continue;
    bad_value:
        fprintf(stderr, "fw-linux: bad value '%s' for --%s\n", optarg, argv[optind - 1] + 2);
        return -1;
    }
    if (optind < argc) {
        fprintf(stderr, "fw-linux: unexpected argument '%s'\n", argv[optind]);
        return -1;
    }
    if (modes == 3) {
        fprintf(stderr, "fw-linux: --lockstep and --realtime exclude each other\n");
        return -1;
    }
    if (o->ifname == NULL && o->fd < 0) {
        fprintf(stderr, "fw-linux: --if IFNAME is required\n");
        usage(stderr);
        return -1;
    }
    return 0;
}

static const uint32_t rx_ids[] = {HC_CAN_ID_SENSOR_1, HC_CAN_ID_SENSOR_2, HC_CAN_ID_CMD_MODE,
                                  HC_CAN_ID_CMD_X_D,  HC_CAN_ID_CMD_Z_D,  HC_CAN_ID_CMD_FX_D,
                                  HC_CAN_ID_CMD_FZ_D};

/* --auto-run: ARM once a valid sample is in, then RUN; once RUNNING was reached it does
 * nothing more, so a fault stays latched until an operator clears it. */
static void auto_run(hc_app *app, int *done)
{
    if (*done)
        return;
    if (app->ctrl.mode == HC_CTRL_DISABLED)
        hc_ctrl_command(&app->ctrl, HC_CTRL_CMD_ARM);
    else if (app->ctrl.mode == HC_CTRL_ARMED && hc_ctrl_command(&app->ctrl, HC_CTRL_CMD_RUN) == 0)
        *done = 1;
}

/* One line on stderr when a step latched a fault: which, after how many missed steps, and the
 * safe output it commands (hostsim/faults reads it as the controller's reaction). */
static void report_fault(const hc_app *app, uint8_t *mode_before, uint32_t missed)
{
    if (app->ctrl.mode == HC_CTRL_FAULT && *mode_before != HC_CTRL_FAULT)
        fprintf(stderr, "fw-linux: FAULT %s latched at step %" PRIu32 " after %" PRIu32
                        " missed step(s); hold torque %.4f %.4f N m\n",
                hc_fault_name(app->ctrl.fault), app->ctrl.count.steps, missed,
                (double)app->out.tau_nm[0], (double)app->out.tau_nm[1]);
    *mode_before = app->ctrl.mode;
}

static int fatal_link(const fw_opts *o, int rc)
{
    fprintf(stderr, "fw-linux: CAN receive on %s failed: %s\n", o->ifname ? o->ifname : "fd",
            strerror(-rc));
    return 1;
}

static int run_lockstep(const fw_opts *o, hc_app *app, hc_can_link *link)
{
    int auto_done = !o->auto_run;
    long steps = 0;
    int down_reported = 0;
    uint8_t mode = app->ctrl.mode;
    uint64_t t_last_us = now_us(NULL);
    uint32_t silent = 0;   /* watchdog periods without a sensor step */
    while (!g_stop && (o->max_steps == 0 || steps < o->max_steps)) {
        hc_can_frame f;
        int64_t t_ns;
        int wait_ms = 100;
        if (o->miss_ms > 0) {
            const uint64_t due = t_last_us + (uint64_t)o->miss_ms * 1000u, now = now_us(NULL);
            const int64_t left_ms = now >= due ? 0 : (int64_t)((due - now + 999u) / 1000u);
            if (left_ms < wait_ms)
                wait_ms = (int)left_ms;
        }
        const int rc = hc_can_link_recv(link, &f, &t_ns, wait_ms);
        int stepped = 0;
        if (rc == 1) {
            down_reported = 0;
            if (hc_app_rx(app, &f) == 1) {
                const uint32_t missed0 = app->ctrl.count.missed;
                hc_app_step(app);
                steps++;
                stepped = 1;
                report_fault(app, &mode, app->ctrl.count.missed - missed0);
                auto_run(app, &auto_done);
                mode = app->ctrl.mode;
                t_last_us = now_us(NULL);
                silent = 0;
            }
        }
        if (!stepped && o->miss_ms > 0 &&
            now_us(NULL) >= t_last_us + (uint64_t)o->miss_ms * 1000u) {
            /* the plant watchdog (also under a flood of other frames) */
            t_last_us = now_us(NULL);
            if (app->ctrl.mode != HC_CTRL_DISABLED &&
                ++silent > app->ctrl.cfg.max_missed_steps) {
                if (app->ctrl.mode != HC_CTRL_FAULT)
                    hc_ctrl_report_fault(&app->ctrl, HC_FAULT_SENSOR_TIMEOUT);
                hc_app_step(app);   /* the hold output, on the bus now */
                steps++;
                report_fault(app, &mode, silent);
            }
        }
        if (rc >= 0) {
            if (!stepped)
                hc_app_idle(app);   /* heartbeats keep coming, also under a flood */
        } else if (rc == -EINTR) {
            continue;
        } else if (rc == -ENETDOWN) {
            if (!down_reported)
                fprintf(stderr, "fw-linux: interface down; waiting\n");
            down_reported = 1;
            hc_ctrl_report_fault(&app->ctrl, HC_FAULT_PLATFORM);
            struct timespec ts = {0, 100000000};
            nanosleep(&ts, NULL);
        } else {
            return fatal_link(o, rc);
        }
    }
    return 0;
}

static void ts_add_ns(struct timespec *t, long ns)
{
    t->tv_nsec += ns;
    while (t->tv_nsec >= 1000000000L) {
        t->tv_nsec -= 1000000000L;
        t->tv_sec++;
    }
}

static int ts_before(const struct timespec *a, const struct timespec *b)
{
    return a->tv_sec < b->tv_sec || (a->tv_sec == b->tv_sec && a->tv_nsec < b->tv_nsec);
}

static void realtime_setup(void)
{
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
        fprintf(stderr, "fw-linux: mlockall not permitted (%s): running without locked memory\n",
                strerror(errno));
    else
        fprintf(stderr, "fw-linux: memory locked (mlockall)\n");
    struct sched_param sp = {.sched_priority = 80};
    if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0)
        fprintf(stderr, "fw-linux: SCHED_FIFO not permitted (%s): running at normal priority\n",
                strerror(errno));
    else
        fprintf(stderr, "fw-linux: SCHED_FIFO priority %d\n", sp.sched_priority);
}

static int64_t ts_ns(const struct timespec *t)
{
    return (int64_t)t->tv_sec * 1000000000 + t->tv_nsec;
}

/* the realtime loop's timing (static: 3 x 80 KiB, not on the stack) */
static fw_rt_hist g_period_err, g_wake_late, g_compute;

static void print_timing(void)
{
    const fw_rt_hist *h[3] = {&g_period_err, &g_wake_late, &g_compute};
    const char *name[3] = {"period_err_us", "wake_late_us", "compute_us"};
    printf("fw-linux: timing");
    for (int i = 0; i < 3; ++i)
        printf(" %s p50 %.1f p99 %.1f max %.1f", name[i], fw_rt_hist_pct_us(h[i], 50),
               fw_rt_hist_pct_us(h[i], 99), (double)h[i]->max_ns * 1e-3);
    printf(" n %" PRIu64 "\n", g_period_err.n);
}

static int run_realtime(const fw_opts *o, hc_app *app, hc_can_link *link, long period_ns)
{
    realtime_setup();
    fw_rt_hist_reset(&g_period_err);
    fw_rt_hist_reset(&g_wake_late);
    fw_rt_hist_reset(&g_compute);
    int64_t prev_wake = -1;
    int auto_done = !o->auto_run;
    long steps = 0;
    int overrun_run = 0;
    uint8_t mode = app->ctrl.mode;
    struct timespec next;
    clock_gettime(CLOCK_MONOTONIC, &next);
    ts_add_ns(&next, period_ns);
    while (!g_stop && (o->max_steps == 0 || steps < o->max_steps)) {
        const int src = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, NULL);
        if (src == EINTR)
            continue;
        struct timespec wake_ts;
        clock_gettime(CLOCK_MONOTONIC, &wake_ts);
        const int64_t wake = ts_ns(&wake_ts);
        fw_rt_hist_add(&g_wake_late, wake - ts_ns(&next));
        if (prev_wake >= 0)
            fw_rt_hist_add(&g_period_err, llabs(wake - prev_wake - period_ns));
        prev_wake = wake;
        int samples = 0, rc;
        hc_can_frame f;
        int64_t t_ns;
        while ((rc = hc_can_link_recv(link, &f, &t_ns, 0)) == 1)
            if (hc_app_rx(app, &f) == 1)
                samples++;
        if (rc < 0 && rc != -EINTR && rc != -ENETDOWN)
            return fatal_link(o, rc);
        for (int i = 1; i < samples; ++i)
            hc_app_report_late(app);
        const uint32_t missed0 = app->ctrl.count.missed;
        hc_app_step(app);
        steps++;
        const uint32_t lost = app->ctrl.count.missed - missed0;
        report_fault(app, &mode, lost > app->ctrl.missed_run ? lost : app->ctrl.missed_run);
        auto_run(app, &auto_done);
        mode = app->ctrl.mode;
        ts_add_ns(&next, period_ns);
        struct timespec now;
        clock_gettime(CLOCK_MONOTONIC, &now);
        fw_rt_hist_add(&g_compute, ts_ns(&now) - wake);
        if (ts_before(&next, &now)) {
            /* this step ended after the next deadline: count it and skip the periods missed */
            hc_app_report_overrun(app);
            if (++overrun_run >= 10)
                hc_ctrl_report_fault(&app->ctrl, HC_FAULT_OVERRUN);
            while (ts_before(&next, &now))
                ts_add_ns(&next, period_ns);
        } else {
            overrun_run = 0;
        }
    }
    return 0;
}

static void print_counters(const hc_app *app, const hc_can_link *link)
{
    const hc_ctrl_counters *c = &app->ctrl.count;
    const hc_app_counters *a = &app->count;
    printf("fw-linux: mode %d fault %d (%s)\n", app->ctrl.mode, app->ctrl.fault,
           hc_fault_name(app->ctrl.fault));
    printf("fw-linux: steps %" PRIu32 " samples %" PRIu32 " missed %" PRIu32 " held %" PRIu32
           " saturated %" PRIu32 " faults %" PRIu32 "\n",
           c->steps, a->samples, c->missed, c->held, c->saturated, c->faults);
    printf("fw-linux: rx %" PRIu32 " rx_dropped %" PRIu32 " e2e_errors %" PRIu32
           " cmds %" PRIu32 " cmds_rejected %" PRIu32 " cmds_forged %" PRIu32
           " cmds_stale %" PRIu32 " cmds_throttled %" PRIu32 " cmds_locked %" PRIu32
           " cmds_no_epoch %" PRIu32 " cmd_fv_forged %" PRIu32 "\n",
           a->rx_frames, a->rx_dropped, hc_can_e2e_total_errors(&app->e2e), a->cmds, c->rejected,
           a->cmds_forged, a->cmds_stale, a->cmds_throttled, a->cmds_locked, a->cmds_no_epoch,
           a->cmd_fv_forged);
    printf("fw-linux: boot_epoch %" PRIu32 "\n", app->secoc.epoch);
    printf("fw-linux: security event %u lockouts %" PRIu32 "\n", (unsigned)app->budget.security_event,
           app->budget.lockouts);
    printf("fw-linux: tx %" PRIu32 " tx_drops %" PRIu32 " overruns %" PRIu32 " late %" PRIu32
           " kernel_rx_drops %" PRIu64 "\n",
           a->tx_frames, a->tx_drops, a->overruns, a->late, link->stats.rx_kernel_drops);
    /* The E2E checker's counts of the two sensor IDs (summed), for hostsim/faults. */
    hc_can_e2e_counts s = {0, 0, 0, 0, 0, 0, 0, 0, 0};
    const uint32_t sid[2] = {HC_CAN_ID_SENSOR_1, HC_CAN_ID_SENSOR_2};
    for (int i = 0; i < 2; ++i) {
        const hc_can_e2e_counts *e = hc_can_e2e_counts_of(&app->e2e, sid[i]);
        s.ok += e->ok;
        s.crc_errors += e->crc_errors;
        s.len_errors += e->len_errors;
        s.reserved_errors += e->reserved_errors;
        s.range_errors += e->range_errors;
        s.repeats += e->repeats;
        s.stale += e->stale;
        s.gaps += e->gaps;
        s.lost += e->lost;
    }
    printf("fw-linux: sensor_e2e ok %" PRIu32 " crc %" PRIu32 " len %" PRIu32 " reserved %" PRIu32
           " range %" PRIu32 " repeats %" PRIu32 " stale %" PRIu32 " gaps %" PRIu32
           " lost %" PRIu32 " unknown_id %" PRIu32 "\n",
           s.ok, s.crc_errors, s.len_errors, s.reserved_errors, s.range_errors, s.repeats, s.stale,
           s.gaps, s.lost, a->rx_unknown);
}

/* The epoch of this start from the store; -1 on a file system error (printed). A corrupt or
 * used-up store gives HC_BOOT_EPOCH_NONE (printed): the run refuses every command. */
static int boot_epoch(const fw_opts *o, uint32_t *epoch)
{
    char path[4096], why[4400];
    const char *p = o->epoch_file;
    if (p == NULL) {
        if (epoch_file_default_path(path, sizeof path) < 0) {
            fprintf(stderr, "fw-linux: no boot epoch file: set HC_STATE_DIR or HOME, or give "
                            "--epoch-file\n");
            return -1;
        }
        p = path;
    }
    int status;
    const int rc = epoch_file_start(p, epoch, &status, why, sizeof why);
    if (rc == -EBADMSG || rc == -ERANGE) {
        fprintf(stderr, "fw-linux: %s\n", why);
        return 0;
    }
    if (rc < 0) {
        fprintf(stderr, "fw-linux: %s\n", why);
        return -1;
    }
    fprintf(stderr, "fw-linux: %s\n", why);
    return 0;
}

int main(int argc, char **argv)
{
    fw_opts o;
    const int prc = parse_args(argc, argv, &o);
    if (prc != 0)
        return prc > 0 ? 0 : 2;
    const hc_design *design = find_design(o.design);
    if (design == NULL) {
        fprintf(stderr, "fw-linux: no design '%s' linked in; available:\n", o.design);
        list_designs(stderr);
        return 2;
    }
    hc_app_config cfg;
    hc_app_config_default(&cfg, design);
    cfg.secoc_key = hc_secoc_key;   /* provisioned at build time (firmware/port/hc_secoc_key.h) */
    cfg.secoc_fv_floor = (uint32_t)o.fv_floor;
    if (o.period_us != 0)
        cfg.ctrl.period_s = (float)o.period_us * 1e-6f;
    const long period_ns = (long)llroundf(cfg.ctrl.period_s * 1e9f);
    if (fabsf(cfg.ctrl.period_s - design->ts_s) > 1e-4f * design->ts_s) {
        fprintf(stderr, "fw-linux: --period-us %ld does not match design %s (ts %g s)\n",
                o.period_us, o.design, (double)design->ts_s);
        return 2;
    }

    hc_can_link link;
    /* No kernel filter: every standard frame reaches hc_app_rx, so foreign and unknown IDs are
     * counted (rx_unknown) instead of vanishing in the filter; rx_ids documents what is used. */
    (void)rx_ids;
    int rc = o.fd >= 0 ? hc_can_link_adopt_fd(&link, o.fd, "fd")
                       : hc_can_link_open(&link, o.ifname, NULL, 0);
    if (rc == -ENODEV) {
        fprintf(stderr, "fw-linux: no CAN interface %s (create one: ip link add dev %s type vcan "
                        "&& ip link set up %s)\n", o.ifname, o.ifname, o.ifname);
        return 1;
    }
    if (rc == -EAFNOSUPPORT) {
        fprintf(stderr, "fw-linux: no CAN interface %s: this kernel has no CAN support "
                        "(use tests/vm/with-vcan)\n", o.ifname);
        return 1;
    }
    if (rc < 0) {
        fprintf(stderr, "fw-linux: cannot open CAN %s: %s\n", o.ifname ? o.ifname : "fd",
                strerror(-rc));
        return 1;
    }

    /* the epoch last, after every argument and the link are known good: a start that fails
     * before this uses none up */
    if (boot_epoch(&o, &cfg.boot_epoch) < 0) {
        hc_can_link_close(&link);
        return 1;
    }
    const hc_port port = {&link, link_send, now_us, die};
    static hc_app app;
    rc = hc_app_init(&app, &cfg, &port);
    if (rc < 0) {
        fprintf(stderr, "fw-linux: design %s rejected by the core (%s)\n", o.design, strerror(-rc));
        hc_can_link_close(&link);
        return 2;
    }
    if (o.have_target) {
        const float x[2] = {o.target[0], o.target[1]}, f[2] = {o.target[2], o.target[3]};
        if (hc_ctrl_set_target(&app.ctrl, x, f, o.ramp_s) < 0) {
            fprintf(stderr, "fw-linux: --target %g,%g,%g,%g --ramp-s %g is out of range\n",
                    (double)x[0], (double)x[1], (double)f[0], (double)f[1], (double)o.ramp_s);
            hc_can_link_close(&link);
            return 2;
        }
    }

    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);

    fprintf(stderr, "fw-linux: %s on %s, design %s (nx %u), period %ld us%s\n",
            o.realtime ? "realtime" : "lockstep", o.ifname ? o.ifname : "fd", o.design,
            (unsigned)design->nx, period_ns / 1000, o.auto_run ? ", auto-run" : "");
    rc = o.realtime ? run_realtime(&o, &app, &link, period_ns) : run_lockstep(&o, &app, &link);
    print_counters(&app, &link);
    if (o.realtime)
        print_timing();
    hc_can_link_close(&link);
    return rc;
}
