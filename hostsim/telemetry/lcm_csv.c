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


#include "hc_input.h"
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
    COL(hinfcontact_controller_t, cmd_fv_frames, K_I64, 1),
    COL(hinfcontact_controller_t, cmds_forged, K_I32, 1),
    COL(hinfcontact_controller_t, cmds_stale, K_I32, 1),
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

/* The LCM log reader (the format of lcm/eventlog.c: sync word 0xEDA1DA01, then big-endian
 * int64 event number, int64 timestamp, int32 channel length, int32 data length, the channel, the
 * data). Ours instead of lcm_eventlog_read_next_event, which callocs whatever data length the
 * file claims: the LCM log fuzzer (tests/telemetry/fuzz_lcm_log.c) made it allocate 1996488705
 * bytes from a corrupt header. Every departure from the format is an error with its byte offset:
 *   - bytes that are not a sync word where an event must start (a file that is not an LCM log,
 *     a corrupted sync word): reported, skipped up to the next sync word, reading goes on;
 *   - an event header with a channel length outside 1..999 or a data length above
 *     HC_LCM_MAX_EVENT_BYTES (no telemetry type comes near it): reported, reading stops;
 *   - a last event cut short (a log truncated, a recorder killed mid-write): reported; every
 *     complete event before it is still converted. */
#define HC_LCM_MAX_EVENT_BYTES (1 << 20)
typedef struct log_event {
    int64_t eventnum, timestamp;
    int32_t channellen, datalen;
    char channel[1000];
    unsigned char *data;
} log_event;

static int read_be(FILE *f, int n, uint64_t *v)
{
    unsigned char b[8];
    if (fread(b, 1, (size_t)n, f) != (size_t)n) return -1;
    *v = 0;
    for (int i = 0; i < n; i++) *v = *v << 8 | b[i];
    return 0;
}

static int cut_short(const char *path, long at, FILE *err)
{
    fprintf(err, "lcm2csv: %s: byte %ld: the last event is cut short (truncated log)\n", path, at);
    return -1;
}

/* 1: an event in ev (free ev->data); 0: end of the log; -1: corrupt, reading stops. Every
 * error is reported on err and counted in *errors. */
static int log_read_next(FILE *f, log_event *ev, const char *path, FILE *err, int *errors)
{
    uint32_t magic = 0;
    uint64_t v = 0;
    long junk = 0, start = ftell(f);
    int c;
    ev->data = NULL;
    for (;;) {
        if ((c = fgetc(f)) == EOF) {
            if (ftell(f) > start) { /* bytes that never became a sync word */
                fprintf(err, "lcm2csv: %s: byte %ld: %ld bytes that are not an LCM event (no sync word "
                             "0xEDA1DA01): not an LCM log, or corrupt\n", path, start, (long)(ftell(f) - start));
                ++*errors;
            }
            return 0;
        }
        magic = magic << 8 | (uint32_t)c;
        if (magic == 0xEDA1DA01u) break;
        if (ftell(f) - start >= 4) junk++;
    }
    const long at = ftell(f) - 4;
    if (junk) {
        fprintf(err, "lcm2csv: %s: byte %ld: %ld bytes that are not an LCM event before the sync word "
                     "at byte %ld (corrupt sync word or data): skipped\n", path, start, junk, at);
        ++*errors;
    }
    int bad = read_be(f, 8, &v);
    ev->eventnum = (int64_t)v;
    bad = bad || read_be(f, 8, &v);
    ev->timestamp = (int64_t)v;
    bad = bad || read_be(f, 4, &v);
    ev->channellen = (int32_t)(uint32_t)v;
    bad = bad || read_be(f, 4, &v);
    ev->datalen = (int32_t)(uint32_t)v;
    if (bad) return ++*errors, cut_short(path, at, err);
    if (ev->channellen <= 0 || ev->channellen >= (int32_t)sizeof ev->channel ||
        ev->datalen < 0 || ev->datalen > HC_LCM_MAX_EVENT_BYTES) {
        fprintf(err, "lcm2csv: %s: byte %ld: event header with channel length %" PRId32 " (1..999) and data "
                     "length %" PRId32 " (0..%d): not an LCM log, or corrupt; read stops here\n",
                path, at, ev->channellen, ev->datalen, HC_LCM_MAX_EVENT_BYTES);
        ++*errors;
        return -1;
    }
    if (fread(ev->channel, 1, (size_t)ev->channellen, f) != (size_t)ev->channellen)
        return ++*errors, cut_short(path, at, err);
    ev->channel[ev->channellen] = '\0';
    ev->data = malloc((size_t)ev->datalen + 1);
    if (ev->data == NULL) {
        fprintf(err, "lcm2csv: %s: out of memory\n", path);
        return ++*errors, -1;
    }
    if (fread(ev->data, 1, (size_t)ev->datalen, f) != (size_t)ev->datalen) {
        free(ev->data);
        ev->data = NULL;
        return ++*errors, cut_short(path, at, err);
    }
    return 1;
}

/* The log, a regular file (hc_input.h); NULL with the reason on err. */
static FILE *open_log(const char *log_path, FILE *err, int *rc)
{
    FILE *log = NULL;
    *rc = hc_input_fopen(log_path, &log);
    if (*rc < 0)
        fprintf(err, "lcm2csv: %s: cannot open as an LCM log: %s\n", log_path, hc_input_strerror(*rc));
    return log;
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
    int orc;
    FILE *log = open_log(log_path, err, &orc);
    if (log == NULL) return orc;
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

    log_event evs, *ev = &evs;
    int got;
    while ((got = log_read_next(log, ev, log_path, err, &errors)) > 0) {
        const chan_type *ct = find_channel(ev->channel);
        if (ct == NULL) {
            size_t u = 0;
            while (u < n_unknown && strcmp(unknown[u], ev->channel) != 0) u++;
            if (u == n_unknown && n_unknown < 8) {
                snprintf(unknown[u], sizeof unknown[u], "%.63s", ev->channel);
                n_unknown++;
            }
            if (u < n_unknown) unknown_n[u]++; else unknown_more++;
            free(ev->data);
            continue;
        }
        if (only != NULL && ct != only) {
            free(ev->data);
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
            free(ev->data);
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
                free(ev->data);
                break;
            }
        }
        if (rows[idx] == 0) write_header(ct, f);
        write_row(ct, ev->timestamp, (const unsigned char *)&msg, f);
        rows[idx]++;
        free(ev->data);
    }
    fclose(log);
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
    if (errors) fprintf(err, "lcm2csv: %s: %d errors (events that did not decode, or a log that is not whole)\n", log_path, errors);
    return rc < 0 ? rc : errors;
}

/* a + b for a >= 0, saturated at INT64_MAX */
static int64_t sat_add(int64_t a, uint64_t b)
{
    return b > (uint64_t)(INT64_MAX - a) ? INT64_MAX : a + (int64_t)b;
}

long long hc_lcm_csv_stats(const char *log_path, FILE *out, FILE *err)
{
    if (log_path == NULL || out == NULL || err == NULL) return -EINVAL;
    int orc, errors = 0;
    FILE *log = open_log(log_path, err, &orc);
    if (log == NULL) return orc;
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
    log_event evs, *ev = &evs;
    while (log_read_next(log, ev, log_path, err, &errors) > 0) {
        size_t i = 0;
        while (i < n && strcmp(ch[i].name, ev->channel) != 0) i++;
        if (i == n) {
            if (n == MAXCH) {
                other++;
                free(ev->data);
                continue;
            }
            memset(&ch[i], 0, sizeof ch[i]);
            snprintf(ch[i].name, sizeof ch[i].name, "%.63s", ev->channel);
            ch[i].first_t = ev->timestamp;
            n++;
        }
        const chan_type *ct = find_channel(ev->channel);
        /* seq is the second field of every known type: decode and read it there */
        if (ct != NULL && ct->decode(ev->data, ev->datalen, &msg) == ev->datalen) {
            int64_t seq;
            memcpy(&seq, (const unsigned char *)&msg + ct->cols[1].offset, sizeof seq);
            /* seq comes from the file: differences in uint64, sums saturated (the fuzzer fed
             * seq = INT64_MIN: 0 - INT64_MIN overflowed, UBSan) */
            if (!ch[i].known) {
                if (seq > 0) ch[i].missing = sat_add(ch[i].missing, (uint64_t)seq); /* seq starts at 0 */
            } else if (seq > ch[i].last_seq) {
                ch[i].missing = sat_add(ch[i].missing, (uint64_t)seq - (uint64_t)ch[i].last_seq - 1u);
            } else {
                ch[i].restarts++;
            }
            ch[i].known = 1;
            ch[i].last_seq = seq;
        }
        ch[i].events++;
        ch[i].last_t = ev->timestamp;
        free(ev->data);
    }
    fclose(log);
    long long missing = 0;
    fprintf(out, "%-16s %8s %8s %9s %8s\n", "channel", "events", "missing", "restarts", "rate_hz");
    for (size_t i = 0; i < n; i++) {
        double span = ((double)ch[i].last_t - (double)ch[i].first_t) * 1e-6;
        double rate = (ch[i].events > 1 && span > 0.0) ? (double)(ch[i].events - 1) / span : 0.0;
        if (ch[i].known) {
            fprintf(out, "%-16s %8" PRId64 " %8" PRId64 " %9" PRId64 " %8.1f\n", ch[i].name,
                    ch[i].events, ch[i].missing, ch[i].restarts, rate);
            missing = sat_add(missing, (uint64_t)ch[i].missing);
        } else {
            fprintf(out, "%-16s %8" PRId64 " %8s %9s %8.1f\n", ch[i].name, ch[i].events, "-", "-",
                    rate);
        }
    }
    if (other) fprintf(out, "(%" PRId64 " events on further channels not listed)\n", other);
    if (errors) {
        fprintf(err, "lcm2csv: %s: %d errors: the log is not whole (counts above cover what was read)\n",
                log_path, errors);
        return -EBADMSG;
    }
    return missing;
}
