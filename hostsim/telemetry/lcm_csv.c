/* lcm_csv.c: see lcm_csv.h. The columns come from one table per type (field name, kind, offset,
 * count) beside the type's .lcm file order, so the header and the rows cannot disagree. */
#define _POSIX_C_SOURCE 200809L
#include "lcm_csv.h"

#include <errno.h>
#include <inttypes.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <lcm/eventlog.h>

#include "hc_telem.h"

typedef enum kind { K_I64, K_I32, K_I8, K_F64 } kind;

typedef struct column {
    const char *name;
    kind k;
    size_t offset;
    int count; /* 1: scalar; n: array name_0..name_{n-1} */
} column;

#define COL(T, f, k, n) {#f, k, offsetof(T, f), n}

/* Field order as in hostsim/lcmtypes/truth_t.lcm. */
static const column truth_cols[] = {
    COL(hinfcontact_truth_t, utime, K_I64, 1),
    COL(hinfcontact_truth_t, seq, K_I64, 1),
    COL(hinfcontact_truth_t, step, K_I64, 1),
    COL(hinfcontact_truth_t, t_s, K_F64, 1),
    COL(hinfcontact_truth_t, q_rad, K_F64, 2),
    COL(hinfcontact_truth_t, qd_rad_s, K_F64, 2),
    COL(hinfcontact_truth_t, tau_nm, K_F64, 2),
    COL(hinfcontact_truth_t, x_m, K_F64, 1),
    COL(hinfcontact_truth_t, z_m, K_F64, 1),
    COL(hinfcontact_truth_t, f_contact_n, K_F64, 2),
    COL(hinfcontact_truth_t, f_sensor_n, K_F64, 2),
    COL(hinfcontact_truth_t, penetration_m, K_F64, 1),
    COL(hinfcontact_truth_t, in_contact, K_I8, 1),
    COL(hinfcontact_truth_t, z_surface_m, K_F64, 1),
    COL(hinfcontact_truth_t, x_d_m, K_F64, 1),
    COL(hinfcontact_truth_t, z_d_m, K_F64, 1),
    COL(hinfcontact_truth_t, f_d_n, K_F64, 2),
    COL(hinfcontact_truth_t, fz_peak_n, K_F64, 1),
};

/* Field order as in hostsim/lcmtypes/controller_t.lcm. */
static const column controller_cols[] = {
    COL(hinfcontact_controller_t, utime, K_I64, 1),
    COL(hinfcontact_controller_t, seq, K_I64, 1),
    COL(hinfcontact_controller_t, torque_frames, K_I64, 1),
    COL(hinfcontact_controller_t, torque_seq, K_I8, 1),
    COL(hinfcontact_controller_t, echo_seq, K_I8, 1),
    COL(hinfcontact_controller_t, tau_nm, K_F64, 2),
    COL(hinfcontact_controller_t, mode, K_I8, 1),
    COL(hinfcontact_controller_t, saturated, K_I8, 1),
    COL(hinfcontact_controller_t, fault, K_I8, 1),
    COL(hinfcontact_controller_t, telemetry_frames, K_I64, 1),
    COL(hinfcontact_controller_t, x_e_m, K_F64, 2),
    COL(hinfcontact_controller_t, f_e_n, K_F64, 2),
    COL(hinfcontact_controller_t, comp_y_m_s2, K_F64, 2),
    COL(hinfcontact_controller_t, loop_time_us, K_F64, 1),
    COL(hinfcontact_controller_t, rx_errors, K_I32, 1),
    COL(hinfcontact_controller_t, overruns, K_I32, 1),
    COL(hinfcontact_controller_t, heartbeat_frames, K_I64, 1),
    COL(hinfcontact_controller_t, fault_code, K_I32, 1),
    COL(hinfcontact_controller_t, protocol_version, K_I32, 1),
    COL(hinfcontact_controller_t, uptime_s, K_F64, 1),
};

/* Field order as in hostsim/lcmtypes/bus_t.lcm. */
static const column bus_cols[] = {
    COL(hinfcontact_bus_t, utime, K_I64, 1),
    COL(hinfcontact_bus_t, seq, K_I64, 1),
    COL(hinfcontact_bus_t, window_s, K_F64, 1),
    COL(hinfcontact_bus_t, n_ids, K_I32, 1),
    COL(hinfcontact_bus_t, id, K_I32, HC_TELEM_BUS_MAX_IDS),
    COL(hinfcontact_bus_t, frames_per_s, K_F64, HC_TELEM_BUS_MAX_IDS),
    COL(hinfcontact_bus_t, frames, K_I64, HC_TELEM_BUS_MAX_IDS),
    COL(hinfcontact_bus_t, lost, K_I64, HC_TELEM_BUS_MAX_IDS),
    COL(hinfcontact_bus_t, crc_errors, K_I64, HC_TELEM_BUS_MAX_IDS),
    COL(hinfcontact_bus_t, bad_frames, K_I64, 1),
    COL(hinfcontact_bus_t, late, K_I64, 1),
    COL(hinfcontact_bus_t, rx_overflow, K_I64, 1),
    COL(hinfcontact_bus_t, bus_load, K_F64, 1),
    COL(hinfcontact_bus_t, bitrate_bps, K_I32, 1),
};

/* Decoders with one signature: decode data into msg (a struct of the type), bytes used or < 0. */
static int dec_truth(const void *d, int n, void *m) { return hinfcontact_truth_t_decode(d, 0, n, m); }
static int dec_ctl(const void *d, int n, void *m) { return hinfcontact_controller_t_decode(d, 0, n, m); }
static int dec_bus(const void *d, int n, void *m) { return hinfcontact_bus_t_decode(d, 0, n, m); }

typedef struct chan_type {
    const char *channel;
    const char *type;
    const column *cols;
    size_t ncols;
    size_t size;
    int (*decode)(const void *data, int len, void *msg);
} chan_type;

#define NCOLS(a) (sizeof(a) / sizeof((a)[0]))
static const chan_type chan_types[] = {
    {HC_TELEM_CHANNEL_TRUTH, "hinfcontact_truth_t", truth_cols, NCOLS(truth_cols),
     sizeof(hinfcontact_truth_t), dec_truth},
    {HC_TELEM_CHANNEL_CONTROLLER, "hinfcontact_controller_t", controller_cols,
     NCOLS(controller_cols), sizeof(hinfcontact_controller_t), dec_ctl},
    {HC_TELEM_CHANNEL_BUS, "hinfcontact_bus_t", bus_cols, NCOLS(bus_cols),
     sizeof(hinfcontact_bus_t), dec_bus},
};
#define NCHAN NCOLS(chan_types)

static const chan_type *find_channel(const char *channel)
{
    for (size_t i = 0; i < NCHAN; i++)
        if (strcmp(chan_types[i].channel, channel) == 0) return &chan_types[i];
    return NULL;
}

static void write_header(const chan_type *ct, FILE *out)
{
    fputs("log_utime", out);
    for (size_t c = 0; c < ct->ncols; c++) {
        if (ct->cols[c].count == 1)
            fprintf(out, ",%s", ct->cols[c].name);
        else
            for (int i = 0; i < ct->cols[c].count; i++) fprintf(out, ",%s_%d", ct->cols[c].name, i);
    }
    fputc('\n', out);
}

static void write_row(const chan_type *ct, int64_t log_utime, const unsigned char *msg, FILE *out)
{
    fprintf(out, "%" PRId64, log_utime);
    for (size_t c = 0; c < ct->ncols; c++) {
        const column *col = &ct->cols[c];
        for (int i = 0; i < col->count; i++) {
            const unsigned char *p = msg + col->offset;
            switch (col->k) {
            case K_I64: { int64_t v; memcpy(&v, p + 8 * (size_t)i, 8); fprintf(out, ",%" PRId64, v); break; }
            case K_I32: { int32_t v; memcpy(&v, p + 4 * (size_t)i, 4); fprintf(out, ",%" PRId32, v); break; }
            case K_I8: { int8_t v; memcpy(&v, p + (size_t)i, 1); fprintf(out, ",%d", v); break; }
            case K_F64: { double v; memcpy(&v, p + 8 * (size_t)i, 8); fprintf(out, ",%.17g", v); break; }
            }
        }
    }
    fputc('\n', out);
}

int hc_lcm_csv_header(const char *channel, FILE *out)
{
    const chan_type *ct = channel ? find_channel(channel) : NULL;
    if (ct == NULL || out == NULL) return -EINVAL;
    write_header(ct, out);
    return 0;
}

int hc_lcm_csv_convert(const char *log_path, const char *channel, FILE *out, const char *outdir,
                       FILE *err)
{
    if (log_path == NULL || err == NULL || (channel != NULL && out == NULL) ||
        (channel == NULL && outdir == NULL))
        return -EINVAL;
    const chan_type *only = NULL;
    if (channel != NULL && (only = find_channel(channel)) == NULL) {
        fprintf(err, "lcm2csv: unknown channel '%s' (known: HC_TRUTH HC_CONTROLLER HC_BUS)\n",
                channel);
        return -EINVAL;
    }
    lcm_eventlog_t *log = lcm_eventlog_create(log_path, "r");
    if (log == NULL) {
        int e = errno ? errno : EIO;
        fprintf(err, "lcm2csv: %s: cannot open as an LCM log: %s\n", log_path, strerror(e));
        return -e;
    }
    FILE *files[NCHAN] = {NULL};
    uint64_t rows[NCHAN] = {0};
    char unknown[8][64];
    uint64_t unknown_n[8] = {0};
    size_t n_unknown = 0;
    uint64_t unknown_more = 0;
    int errors = 0, rc = 0;
    union {
        hinfcontact_truth_t truth;
        hinfcontact_controller_t controller;
        hinfcontact_bus_t bus;
    } msg;

    lcm_eventlog_event_t *ev;
    while ((ev = lcm_eventlog_read_next_event(log)) != NULL) {
        const chan_type *ct = find_channel(ev->channel);
        if (ct == NULL) {
            size_t u = 0;
            while (u < n_unknown && strcmp(unknown[u], ev->channel) != 0) u++;
            if (u == n_unknown && n_unknown < 8) {
                snprintf(unknown[u], sizeof unknown[u], "%s", ev->channel);
                n_unknown++;
            }
            if (u < n_unknown) unknown_n[u]++; else unknown_more++;
            lcm_eventlog_free_event(ev);
            continue;
        }
        if (only != NULL && ct != only) {
            lcm_eventlog_free_event(ev);
            continue;
        }
        size_t idx = (size_t)(ct - chan_types);
        memset(&msg, 0, sizeof msg);
        int used = ct->decode(ev->data, ev->datalen, &msg);
        if (used < 0 || used != ev->datalen) {
            fprintf(err, "lcm2csv: %s: event %" PRId64 " on %s: %d bytes do not decode as %s "
                         "(another type, or truncated)\n",
                    log_path, ev->eventnum, ev->channel, ev->datalen, ct->type);
            errors++;
            lcm_eventlog_free_event(ev);
            continue;
        }
        FILE *f = only ? out : files[idx];
        if (f == NULL) {
            char path[4096];
            snprintf(path, sizeof path, "%s/%s.csv", outdir, ct->channel);
            f = files[idx] = fopen(path, "w");
            if (f == NULL) {
                rc = -errno;
                fprintf(err, "lcm2csv: %s: cannot write: %s\n", path, strerror(errno));
                lcm_eventlog_free_event(ev);
                break;
            }
        }
        if (rows[idx] == 0) write_header(ct, f);
        write_row(ct, ev->timestamp, (const unsigned char *)&msg, f);
        rows[idx]++;
        lcm_eventlog_free_event(ev);
    }
    lcm_eventlog_destroy(log);
    for (size_t i = 0; i < NCHAN; i++) {
        if (files[i] != NULL && fclose(files[i]) != 0 && rc == 0) rc = -EIO;
        if (rows[i]) fprintf(err, "lcm2csv: %s: %" PRIu64 " rows\n", chan_types[i].channel, rows[i]);
    }
    if (only != NULL && rows[only - chan_types] == 0) write_header(only, out);
    for (size_t u = 0; u < n_unknown; u++)
        fprintf(err, "lcm2csv: skipped %" PRIu64 " events on %s (no known type)\n", unknown_n[u],
                unknown[u]);
    if (unknown_more)
        fprintf(err, "lcm2csv: skipped %" PRIu64 " events on further unknown channels\n",
                unknown_more);
    if (errors) fprintf(err, "lcm2csv: %s: %d events did not decode\n", log_path, errors);
    return rc < 0 ? rc : errors;
}

long long hc_lcm_csv_stats(const char *log_path, FILE *out, FILE *err)
{
    if (log_path == NULL || out == NULL || err == NULL) return -EINVAL;
    lcm_eventlog_t *log = lcm_eventlog_create(log_path, "r");
    if (log == NULL) {
        int e = errno ? errno : EIO;
        fprintf(err, "lcm2csv: %s: cannot open as an LCM log: %s\n", log_path, strerror(e));
        return -e;
    }
    enum { MAXCH = 32 };
    struct {
        char name[64];
        int known;
        int64_t events, missing, restarts, last_seq, first_t, last_t;
    } ch[MAXCH];
    size_t n = 0;
    int64_t other = 0;
    union {
        hinfcontact_truth_t truth;
        hinfcontact_controller_t controller;
        hinfcontact_bus_t bus;
    } msg;
    lcm_eventlog_event_t *ev;
    while ((ev = lcm_eventlog_read_next_event(log)) != NULL) {
        size_t i = 0;
        while (i < n && strcmp(ch[i].name, ev->channel) != 0) i++;
        if (i == n) {
            if (n == MAXCH) {
                other++;
                lcm_eventlog_free_event(ev);
                continue;
            }
            memset(&ch[i], 0, sizeof ch[i]);
            snprintf(ch[i].name, sizeof ch[i].name, "%s", ev->channel);
            ch[i].first_t = ev->timestamp;
            n++;
        }
        const chan_type *ct = find_channel(ev->channel);
        /* seq is the second field of every known type: decode and read it there */
        if (ct != NULL && ct->decode(ev->data, ev->datalen, &msg) == ev->datalen) {
            int64_t seq;
            memcpy(&seq, (const unsigned char *)&msg + ct->cols[1].offset, sizeof seq);
            if (!ch[i].known) {
                if (seq > 0) ch[i].missing += seq; /* seq starts at 0: these came before */
            } else if (seq > ch[i].last_seq) {
                ch[i].missing += seq - ch[i].last_seq - 1;
            } else {
                ch[i].restarts++;
            }
            ch[i].known = 1;
            ch[i].last_seq = seq;
        }
        ch[i].events++;
        ch[i].last_t = ev->timestamp;
        lcm_eventlog_free_event(ev);
    }
    lcm_eventlog_destroy(log);
    long long missing = 0;
    fprintf(out, "%-16s %8s %8s %9s %8s\n", "channel", "events", "missing", "restarts", "rate_hz");
    for (size_t i = 0; i < n; i++) {
        double span = (double)(ch[i].last_t - ch[i].first_t) * 1e-6;
        double rate = (ch[i].events > 1 && span > 0.0) ? (double)(ch[i].events - 1) / span : 0.0;
        if (ch[i].known) {
            fprintf(out, "%-16s %8" PRId64 " %8" PRId64 " %9" PRId64 " %8.1f\n", ch[i].name,
                    ch[i].events, ch[i].missing, ch[i].restarts, rate);
            missing += ch[i].missing;
        } else {
            fprintf(out, "%-16s %8" PRId64 " %8s %9s %8.1f\n", ch[i].name, ch[i].events, "-", "-",
                    rate);
        }
    }
    if (other) fprintf(out, "(%" PRId64 " events on further channels not listed)\n", other);
    return missing;
}
