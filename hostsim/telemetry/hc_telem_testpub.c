/* hc-telem-testpub: a TEST SOURCE of telemetry, not a simulation. Publishes every channel
 * (HC_TRUTH, HC_CONTROLLER, HC_BUS) at a fixed rate for a fixed time with synthetic values, so
 * lcm-spy, lcm-logger, lcm2csv and the network setup can be checked without a HIL run.
 *
 *   hc-telem-testpub [--rate HZ] [--duration S] [--lcm-url URL]     (defaults 1000 Hz, 3 s, LCM's)
 *
 * The values are labelled synthetic: q = (60 deg - a(t), -120 deg) with a(t) = 0.04 sin(pi t)
 * through the paper's arm kinematics (links 2 m: x = 2 c1 + 2 c12 = 2 cos a, z = 2 s1 + 2 s12
 * = -2 sin a), so the tool moves 8 cm up and down about (2, 0); a spring surface 7.9 cm below,
 * f_z = -E * penetration (f applied by the end effector, z up), E = 1e5 N/m. Bus IDs 0x7F0..
 * are outside the protocol's ID range on purpose. Prints the publish counts at exit; exits 1
 * if any publish failed. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hc_cli.h"
#include "hc_telem.h"

#define PI 3.14159265358979323846

static volatile sig_atomic_t stop;
static void on_signal(int sig) { (void)sig; stop = 1; }

static const char usage_text[] = "usage: hc-telem-testpub [--rate HZ] [--duration S] [--lcm-url URL]\n";
static int usage(void) { return hc_cli_usage_error("hc-telem-testpub", usage_text, NULL); }

int main(int argc, char **argv)
{
    double rate = 1000.0, duration = 3.0;
    const char *url = NULL;
    if (hc_cli_info(argc, argv, "hc-telem-testpub", usage_text)) return 0;
    for (int i = 1; i < argc; i++) {
        char *end = NULL;
        if (strcmp(argv[i], "--rate") == 0 && i + 1 < argc) {
            rate = strtod(argv[++i], &end);
            if (*end || !(rate > 0.0 && rate <= 100000.0)) return usage();
        } else if (strcmp(argv[i], "--duration") == 0 && i + 1 < argc) {
            duration = strtod(argv[++i], &end);
            if (*end || !(duration > 0.0 && duration < 86400.0)) return usage();
        } else if (strcmp(argv[i], "--lcm-url") == 0 && i + 1 < argc) {
            url = argv[++i];
        } else {
            return usage();
        }
    }
    hc_telem *t = NULL;
    int rc = hc_telem_open(&t, url);
    if (rc < 0) {
        fprintf(stderr, "hc-telem-testpub: cannot open LCM on %s: %s\n", url ? url : "(default)",
                strerror(-rc));
        return 1;
    }
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);

    const double ts = 1.0 / rate, e_n_m = 1e5;
    const long steps = (long)llround(duration * rate);
    const double q0[2] = {PI / 3.0, -2.0 * PI / 3.0}; /* (60, -120) deg: tool at (2, 0) */
    const double z_surface = -0.079;
    struct timespec next, first = {0, 0}, last = {0, 0};
    clock_gettime(CLOCK_MONOTONIC, &next);
    long published = 0;
    for (long k = 0; k < steps && !stop; k++) {
        double tk = (double)k * ts;
        double w = 2.0 * PI * 0.5;
        double q[2] = {q0[0] - 0.04 * sin(w * tk), q0[1]};
        double qd[2] = {-0.04 * w * cos(w * tk), 0.0};
        double x = 2.0 * cos(q[0]) + 2.0 * cos(q[0] + q[1]);
        double z = 2.0 * sin(q[0]) + 2.0 * sin(q[0] + q[1]);
        double pen = z < z_surface ? z_surface - z : 0.0;

        hinfcontact_truth_t tr;
        memset(&tr, 0, sizeof tr);
        tr.step = k;
        tr.t_s = tk;
        memcpy(tr.q_rad, q, sizeof q);
        memcpy(tr.qd_rad_s, qd, sizeof qd);
        tr.tau_nm[0] = 20.0 + 0.5 * sin(w * tk);
        tr.tau_nm[1] = 5.0 - 0.5 * sin(w * tk);
        tr.x_m = x;
        tr.z_m = z;
        tr.f_contact_n[1] = -e_n_m * pen;
        tr.f_sensor_n[1] = tr.f_contact_n[1];
        tr.penetration_m = pen;
        tr.in_contact = pen > 0.0;
        tr.z_surface_m = z_surface;
        tr.x_d_m = 2.0;
        tr.z_d_m = z_surface - 1e-4;
        tr.f_d_n[1] = -10.0;
        hc_telem_publish_truth(t, &tr);

        hinfcontact_controller_t c;
        memset(&c, 0, sizeof c);
        c.torque_frames = k + 1;
        c.torque_seq = (int8_t)(k % 16);
        c.echo_seq = (int8_t)(k % 16);
        memcpy(c.tau_nm, tr.tau_nm, sizeof c.tau_nm);
        c.mode = 2;
        c.telemetry_frames = k / 20 + 1;
        c.x_e_m[0] = tr.x_d_m - x;
        c.x_e_m[1] = tr.z_d_m - z;
        c.f_e_n[1] = tr.f_d_n[1] - tr.f_sensor_n[1];
        c.comp_y_m_s2[1] = -0.1 * c.f_e_n[1];
        c.loop_time_us = 12.0 + (double)(k % 7);
        c.heartbeat_frames = k / 100 + 1;
        c.protocol_version = 1;
        c.uptime_s = tk;
        hc_telem_publish_controller(t, &c);

        hinfcontact_bus_t b;
        memset(&b, 0, sizeof b);
        b.window_s = 1.0;
        b.n_ids = 3;
        for (int i = 0; i < 3; i++) {
            b.id[i] = 0x7F0 + i;
            b.frames_per_s[i] = rate;
            b.frames[i] = k + 1;
        }
        b.bus_load = 3.0 * 135.0 * rate / 1e6;
        b.bitrate_bps = 1000000;
        hc_telem_publish_bus(t, &b);
        clock_gettime(CLOCK_MONOTONIC, published == 0 ? &first : &last);
        published++;

        long ns = (long)llround(ts * 1e9);
        next.tv_nsec += ns % 1000000000L;
        next.tv_sec += ns / 1000000000L + next.tv_nsec / 1000000000L;
        next.tv_nsec %= 1000000000L;
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, NULL) == EINTR && !stop) {
        }
    }
    /* The rate this process achieved, first to last publish: on a loaded machine it is below
     * --rate, and a recorder of these messages must see the same rate (nothing throttled). */
    if (published > 1) {
        double span = (double)(last.tv_sec - first.tv_sec) + 1e-9 * (double)(last.tv_nsec - first.tv_nsec);
        fprintf(stderr, "hc-telem-testpub: %ld steps, achieved %.1f Hz (asked %.1f Hz)\n", published,
                span > 0.0 ? (double)(published - 1) / span : 0.0, rate);
    }
    return hc_telem_close(t, stderr) == 0 ? 0 : 1;
}
