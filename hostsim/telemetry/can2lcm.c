/* can2lcm: the CAN-to-LCM bridge. Reads a CAN interface (a real board on can0, or vcan0 during
 * a HIL run) or a candump log, and publishes HC_CONTROLLER and HC_BUS exactly as hostsim does,
 * through the same decoder (hc_bridge.h), so hardware is monitored like the simulation.
 *
 *   can2lcm --if can0 [options]              live, until SIGINT/SIGTERM
 *   can2lcm [options] bus.log                a candump log ("-": stdin), then exit
 * options:
 *   --lcm-url URL      LCM URL (default: $LCM_DEFAULT_URL or LCM's multicast);
 *                      "file:///path/out.lcm?mode=w" writes an LCM log directly
 *   --speed X          a log only: replay at X times the log's pace (default 0: as fast as
 *                      possible, right for file:// URLs; use 1 to watch in lcm-spy)
 *   --bitrate BPS      for the bus load (default 1000000)
 *   --bus-period-ms MS HC_BUS period in bus time (default 1: the control rate)
 *   --window-ms MS     rates and load window (default 100)
 *
 * Message times (utime) are the frames' time stamps: kernel receive time live, the log's
 * time from a log, so a log converts to the same LCM messages every time. Bad candump lines
 * are reported with their line numbers and counted; bad frames are counted per ID (HC_BUS).
 * A log is one bus: a frame on another interface than the log's first is a bad line (the E2E
 * counters of two buses are not one sequence); CAN FD lines are named as such. A log file must
 * be a regular file (can/linux/hc_input.h); --help, --version: can/linux/hc_cli.h.
 * At exit prints the frame, E2E and publish counts. Exit status 0; 1 when publishing failed,
 * the interface or log could not be read, or a log line was bad; 2 on usage errors.
 */
#define _GNU_SOURCE
#include <errno.h>
#include <inttypes.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>

#include "hc_bridge.h"
#include "hc_can_link.h"
#include "hc_can_table.h"
#include "hc_candump.h"
#include "hc_cli.h"
#include "hc_input.h"
#include "hc_telem.h"

static volatile sig_atomic_t stop;
static void on_signal(int sig) { (void)sig; stop = 1; }

static const char usage_text[] =
    "usage: can2lcm (--if IFACE | LOG|-) [--lcm-url URL] [--speed X] [--bitrate BPS]\n"
    "               [--bus-period-ms MS] [--window-ms MS]\n";
static int usage(void) { return hc_cli_usage_error("can2lcm", usage_text, NULL); }

static int parse_num(const char *s, double lo, double hi, double *out)
{
    char *end = NULL;
    errno = 0;
    double v = strtod(s, &end);
    if (errno || end == s || *end || !(v >= lo && v <= hi)) return -1;
    *out = v;
    return 0;
}

typedef struct run {
    hc_bridge *bridge;
    hc_telem *telem;
    uint64_t frames;
} run;

static void feed(run *r, int64_t t_us, const hc_can_frame *f)
{
    hinfcontact_controller_t ctl;
    hinfcontact_bus_t bus;
    int due = hc_bridge_feed(r->bridge, t_us, f, &ctl, &bus);
    r->frames++;
    if (due & HC_BRIDGE_BUS) hc_telem_publish_bus(r->telem, &bus);
    if (due & HC_BRIDGE_CONTROLLER) hc_telem_publish_controller(r->telem, &ctl);
}

static void sleep_until_us(int64_t mono_us)
{
    struct timespec ts = {(time_t)(mono_us / 1000000), (long)(mono_us % 1000000) * 1000};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR && !stop) {
    }
}

static int64_t mono_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

static int from_log(run *r, const char *path, double speed)
{
    FILE *fp = stdin;
    const int orc = strcmp(path, "-") == 0 ? 0 : hc_input_fopen(path, &fp);
    if (orc < 0) {
        fprintf(stderr, "can2lcm: %s: cannot open: %s\n", path, hc_input_strerror(orc));
        return orc;
    }
    char bus_if[sizeof ((hc_candump_rec *)0)->ifname] = "";
    hc_candump_reader rd;
    hc_candump_reader_init(&rd, fp);
    hc_candump_rec rec;
    int rc, bad = 0;
    int64_t t0_log = -1, t0_mono = 0, last_us = INT64_MIN;
    while (!stop && (rc = hc_candump_next(&rd, &rec)) != 0) {
        if (rc == -EIO) {
            fprintf(stderr, "can2lcm: %s: read error after line %lu\n", path, rd.line_no);
            bad++;
            break;
        }
        if (rc < 0) {
            fprintf(stderr, "can2lcm: %s:%lu: %s; line skipped\n", path, rd.line_no, hc_candump_strerror(rc));
            bad++;
            continue;
        }
        if (!bus_if[0]) {
            memcpy(bus_if, rec.ifname, sizeof bus_if);
        } else if (strcmp(bus_if, rec.ifname) != 0) {
            fprintf(stderr, "can2lcm: %s:%lu: a frame on %s in a log of %s: one bus per log; line skipped\n",
                    path, rd.line_no, rec.ifname, bus_if);
            bad++;
            continue;
        }
        int64_t t_us = rec.t_ns / 1000;
        if (t_us < last_us) {
            fprintf(stderr, "can2lcm: %s:%lu: time stamp goes backwards; line skipped\n", path,
                    rd.line_no);
            bad++;
            continue;
        }
        last_us = t_us;
        if (speed > 0.0) {
            if (t0_log < 0) {
                t0_log = t_us;
                t0_mono = mono_us();
            }
            sleep_until_us(t0_mono + (int64_t)((double)(t_us - t0_log) / speed));
        }
        feed(r, t_us, &rec.frame);
    }
    if (fp != stdin) fclose(fp);
    if (last_us != INT64_MIN) { /* the last, partial bus period */
        hinfcontact_bus_t bus;
        hc_bridge_bus(r->bridge, last_us, &bus);
        hc_telem_publish_bus(r->telem, &bus);
    }
    if (bad) fprintf(stderr, "can2lcm: %s: %d bad lines\n", path, bad);
    return bad ? -EINVAL : 0;
}

static int from_if(run *r, const char *ifname)
{
    hc_can_link link;
    int rc = hc_can_link_open(&link, ifname, NULL, 0);
    if (rc < 0) {
        if (rc == -ENODEV)
            fprintf(stderr, "can2lcm: no CAN interface %s (ip link show; for a board: ip link set "
                            "can0 up type can bitrate 1000000)\n", ifname);
        else
            fprintf(stderr, "can2lcm: %s: cannot open: %s\n", ifname, strerror(-rc));
        return rc;
    }
    /* A deeper receive queue than the default ~200 KiB (about 250 CAN frames: each costs a
     * whole socket buffer): a busy host (or a VM) must not drop frames the kernel already has
     * while this thread writes the log; drops still show as rx_overflow (SO_RXQ_OVFL).
     * SO_RCVBUF is capped at net.core.rmem_max (212992 by default), so as root (CAP_NET_ADMIN)
     * SO_RCVBUFFORCE sets the 4 MiB regardless; otherwise the capped value stays. */
    int rcvbuf = 4 << 20, fd = hc_can_link_fd(&link);
    if (setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &rcvbuf, sizeof rcvbuf) != 0 &&
        setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf) != 0)
        fprintf(stderr, "can2lcm: %s: SO_RCVBUF: %s (keeping the default)\n", ifname,
                strerror(errno));
    int got = 0;
    socklen_t glen = sizeof got;
    if (getsockopt(fd, SOL_SOCKET, SO_RCVBUF, &got, &glen) == 0 && got < rcvbuf)
        fprintf(stderr, "can2lcm: %s: receive buffer %d bytes (net.core.rmem_max caps it; as "
                        "root it would be %d)\n", ifname, got, 2 * rcvbuf);
    fprintf(stderr, "can2lcm: reading %s\n", ifname);
    while (!stop) {
        hc_can_frame f;
        int64_t t_ns = 0;
        rc = hc_can_link_recv(&link, &f, &t_ns, 100);
        if (rc == 0) continue;
        if (rc < 0) {
            if (rc == -EINTR) continue;
            fprintf(stderr, "can2lcm: %s: %s\n", ifname,
                    rc == -ENETDOWN ? "interface is down" : strerror(-rc));
            break;
        }
        hc_bridge_set_rx_overflow(r->bridge, (int64_t)link.stats.rx_kernel_drops);
        feed(r, t_ns / 1000, &f);
    }
    fprintf(stderr, "can2lcm: %s: %" PRIu64 " frames, %" PRIu64 " dropped by the kernel, %" PRIu64
                    " ignored (error/RTR/extended/FD)\n",
            ifname, link.stats.rx_frames, link.stats.rx_kernel_drops, link.stats.rx_ignored);
    hc_can_link_close(&link);
    return rc < 0 && !stop ? rc : 0;
}

static void report(const hc_bridge *b)
{
    fprintf(stderr, "can2lcm: %-18s %8s %8s %6s %6s %6s\n", "message", "frames", "ok", "lost",
            "crc", "other");
    for (unsigned i = 0; i < HC_CAN_N_MESSAGES; i++) {
        const hc_can_message *m = hc_can_message_at(i);
        const hc_can_e2e_counts *c = &b->e2e.msg[i];
        int64_t seen = 0;
        for (int k = 0; k < b->n_ids; k++)
            if (b->ids[k].id == m->id) seen = b->ids[k].frames;
        if (seen == 0) continue;
        fprintf(stderr, "can2lcm: 0x%03" PRIx32 " %-12s %8" PRId64 " %8" PRIu32 " %6" PRIu32
                        " %6" PRIu32 " %6" PRIu32 "\n",
                m->id, m->name, seen, c->ok, c->lost, c->crc_errors,
                c->len_errors + c->reserved_errors + c->range_errors + c->repeats);
    }
    if (b->e2e.unknown_id)
        fprintf(stderr, "can2lcm: %" PRIu32 " frames with IDs not in the table\n", b->e2e.unknown_id);
    fprintf(stderr, "can2lcm: %" PRId64 " late torque frames\n", b->late);
}

int main(int argc, char **argv)
{
    const char *ifname = NULL, *log = NULL, *url = NULL;
    double speed = 0.0, bitrate = HC_BRIDGE_DEFAULT_BITRATE_BPS,
           period_ms = HC_BRIDGE_DEFAULT_BUS_PERIOD_US / 1000.0,
           window_ms = HC_BRIDGE_DEFAULT_WINDOW_US / 1000.0;
    if (hc_cli_info(argc, argv, "can2lcm", usage_text)) return 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if ((a[0] != '-' || strcmp(a, "-") == 0) && log == NULL) {
            log = a;
            continue;
        }
        if (v == NULL) return usage();
        if (strcmp(a, "--if") == 0) ifname = v;
        else if (strcmp(a, "--lcm-url") == 0) url = v;
        else if (strcmp(a, "--speed") == 0) { if (parse_num(v, 0, 1000, &speed)) return usage(); }
        else if (strcmp(a, "--bitrate") == 0) { if (parse_num(v, 1000, 1e7, &bitrate)) return usage(); }
        else if (strcmp(a, "--bus-period-ms") == 0) { if (parse_num(v, 0.01, 60000, &period_ms)) return usage(); }
        else if (strcmp(a, "--window-ms") == 0) { if (parse_num(v, 1, 10000, &window_ms)) return usage(); }
        else return usage();
        i++;
    }
    if ((ifname == NULL) == (log == NULL)) return usage();

    static hc_bridge bridge; /* 128 KiB: not on the stack */
    hc_bridge_config cfg = {(int64_t)(period_ms * 1000.0 + 0.5), (int64_t)(window_ms * 1000.0 + 0.5),
                            (int32_t)bitrate};
    if (hc_bridge_init(&bridge, &cfg) < 0) return usage();
    run r = {&bridge, NULL, 0};
    int rc = hc_telem_open(&r.telem, url);
    if (rc < 0) {
        fprintf(stderr, "can2lcm: cannot open LCM on %s\n", url ? url : "(default URL)");
        return 1;
    }
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);

    rc = log ? from_log(&r, log, speed) : from_if(&r, ifname);
    report(&bridge);
    uint64_t failed = hc_telem_close(r.telem, stderr);
    return (rc < 0 || failed) ? 1 : 0;
}
