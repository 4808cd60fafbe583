/* fuzz_lcm_seed.c: writes the seed logs of the LCM log fuzzer (tests/telemetry/fuzz_lcm_log.c)
 * into DIR, with LCM's own eventlog writer and the generated encoders, so the seeds are real logs
 * of the project's types:
 *   DIR/run.lcm        2 HC_TRUTH (seq 0 and 2: one missing), 1 HC_CONTROLLER, 1 HC_BUS, one event
 *                      on an unknown channel and one HC_BUS-typed event on HC_TRUTH
 *   DIR/truncated.lcm  the same file without its last 7 bytes (a run killed mid-write)
 * Usage: fuzz_lcm_seed DIR. Exit 0, or 1 with a message. */
#define _POSIX_C_SOURCE 200809L
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lcm/eventlog.h>

#include "hc_telem.h"

static int put(lcm_eventlog_t *log, int64_t n, const char *ch, const void *buf, int len)
{
    lcm_eventlog_event_t ev;
    memset(&ev, 0, sizeof ev);
    ev.eventnum = n;
    ev.timestamp = 1700000000000000 + 1000 * n;
    ev.channellen = (int32_t)strlen(ch);
    ev.datalen = len;
    ev.channel = (char *)ch;
    ev.data = (void *)buf;
    return lcm_eventlog_write_event(log, &ev);
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fputs("usage: fuzz_lcm_seed DIR\n", stderr);
        return 1;
    }
    char path[4096], tpath[4096];
    snprintf(path, sizeof path, "%s/run.lcm", argv[1]);
    snprintf(tpath, sizeof tpath, "%s/truncated.lcm", argv[1]);
    lcm_eventlog_t *log = lcm_eventlog_create(path, "w");
    if (log == NULL) {
        perror(path);
        return 1;
    }
    static unsigned char buf[8192];
    hinfcontact_truth_t t;
    hinfcontact_controller_t c;
    hinfcontact_bus_t b;
    memset(&t, 0, sizeof t);
    memset(&c, 0, sizeof c);
    memset(&b, 0, sizeof b);
    int rc = 0, n;
    t.utime = 1700000000000000;
    t.q_rad[0] = 1.0471975511965976;
    t.q_rad[1] = -2.0943951023931953;
    t.f_sensor_n[1] = -10.0;
    t.in_contact = 1;
    n = hinfcontact_truth_t_encode(buf, 0, sizeof buf, &t);
    rc |= n < 0 || put(log, 0, HC_TELEM_CHANNEL_TRUTH, buf, n);
    t.seq = 2;
    t.step = 2;
    n = hinfcontact_truth_t_encode(buf, 0, sizeof buf, &t);
    rc |= n < 0 || put(log, 1, HC_TELEM_CHANNEL_TRUTH, buf, n);
    c.tau_nm[0] = 12.5;
    c.mode = 2;
    c.protocol_version = 1;
    n = hinfcontact_controller_t_encode(buf, 0, sizeof buf, &c);
    rc |= n < 0 || put(log, 2, HC_TELEM_CHANNEL_CONTROLLER, buf, n);
    b.n_ids = 3;
    b.id[0] = 0x10;
    b.id[1] = 0x11;
    b.id[2] = 0x20;
    b.frames[0] = 1000;
    b.bitrate_bps = 1000000;
    n = hinfcontact_bus_t_encode(buf, 0, sizeof buf, &b);
    rc |= n < 0 || put(log, 3, HC_TELEM_CHANNEL_BUS, buf, n);
    rc |= put(log, 4, "OTHER_CHANNEL", "\x01\x02\x03", 3);
    rc |= put(log, 5, HC_TELEM_CHANNEL_TRUTH, buf, n); /* a bus_t on HC_TRUTH */
    lcm_eventlog_destroy(log);
    if (rc) {
        fprintf(stderr, "fuzz_lcm_seed: %s: encode or write failed\n", path);
        return 1;
    }
    FILE *in = fopen(path, "rb"), *out = fopen(tpath, "wb");
    if (in == NULL || out == NULL) {
        perror("fuzz_lcm_seed");
        return 1;
    }
    size_t len = fread(buf, 1, sizeof buf, in);
    if (len < 8 || fwrite(buf, 1, len - 7, out) != len - 7) rc = 1;
    fclose(in);
    if (fclose(out) != 0) rc = 1;
    return rc;
}
