/* hc_telem.c: see hc_telem.h. */
#define _POSIX_C_SOURCE 200809L
#include "hc_telem.h"

#include <errno.h>
#include <inttypes.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <lcm/eventlog.h>

struct hc_telem {
    lcm_t *lcm;           /* every URL but a written log */
    lcm_eventlog_t *log;  /* "file://PATH?mode=w": written here (see hc_telem.h) */
    int64_t last_flush_us;
    int log_errors;       /* flush or close failures of the log (messages lost with them) */
    int64_t next_seq[HC_TELEM_NCHANNELS];
    hc_telem_counts counts;
    unsigned char buf[HC_TELEM_MAX_ENCODED];
};

static const char *const channel_names[HC_TELEM_NCHANNELS] = {
    HC_TELEM_CHANNEL_TRUTH, HC_TELEM_CHANNEL_CONTROLLER, HC_TELEM_CHANNEL_BUS};

const char *hc_telem_channel_name(hc_telem_channel ch)
{
    return ((unsigned)ch < HC_TELEM_NCHANNELS) ? channel_names[ch] : "?";
}

int64_t hc_telem_now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

int hc_telem_open(hc_telem **out, const char *url)
{
    if (out == NULL) return -EINVAL;
    *out = NULL;
    hc_telem *t = calloc(1, sizeof *t);
    if (t == NULL) return -ENOMEM;
    static const char scheme[] = "file://", query[] = "?mode=w";
    size_t n = url ? strlen(url) : 0;
    if (n > sizeof scheme - 1 + sizeof query - 1 && strncmp(url, scheme, sizeof scheme - 1) == 0 &&
        strcmp(url + n - (sizeof query - 1), query) == 0) {
        size_t plen = n - (sizeof scheme - 1) - (sizeof query - 1);
        char *path = malloc(plen + 1);
        if (path == NULL) {
            free(t);
            return -ENOMEM;
        }
        memcpy(path, url + sizeof scheme - 1, plen);
        path[plen] = '\0';
        t->log = lcm_eventlog_create(path, "w");
        int err = errno;
        if (t->log == NULL) fprintf(stderr, "telemetry: %s: cannot write: %s\n", path, strerror(err));
        free(path);
        if (t->log == NULL) {
            free(t);
            return -EIO;
        }
        t->last_flush_us = hc_telem_now_us();
        *out = t;
        return 0;
    }
    t->lcm = lcm_create(url);
    if (t->lcm == NULL) {
        free(t);
        return -EIO;
    }
    *out = t;
    return 0;
}

/* Stamps seq (and utime when 0), counts the outcome. */
static int finish(hc_telem *t, hc_telem_channel ch, int status)
{
    t->next_seq[ch]++;
    if (status == 0) {
        t->counts.published[ch]++;
        return 0;
    }
    t->counts.failed[ch]++;
    return -EIO;
}

#define STAMP(t, ch, msg)                                                     \
    do {                                                                      \
        (msg)->seq = (t)->next_seq[ch];                                       \
        if ((msg)->utime == 0) (msg)->utime = hc_telem_now_us();              \
    } while (0)

/* One event into the written log, in lcm-logger's format (lcm_eventlog), the event time the
 * wall clock now, as LCM's file provider stamps it. 0 or -1. */
static int log_event(hc_telem *t, const char *channel, int len)
{
    lcm_eventlog_event_t ev;
    memset(&ev, 0, sizeof ev);
    ev.timestamp = hc_telem_now_us();
    ev.channellen = (int32_t)strlen(channel);
    ev.datalen = len;
    ev.channel = (char *)channel;
    ev.data = t->buf;
    if (len < 0 || lcm_eventlog_write_event(t->log, &ev) != 0) return -1;
    if (ev.timestamp - t->last_flush_us >= HC_TELEM_LOG_FLUSH_US) {
        t->last_flush_us = ev.timestamp;
        if (fflush(t->log->f) != 0) return -1;
    }
    return 0;
}

/* Encode into t->buf and log it, or publish through LCM. */
#define PUBLISH(t, type, channel, msg)                                                    \
    ((t)->log == NULL ? type##_publish((t)->lcm, channel, msg)                             \
     : type##_encoded_size(msg) > (int)sizeof (t)->buf ? -1                               \
     : log_event(t, channel, type##_encode((t)->buf, 0, (int)sizeof (t)->buf, msg)))

int hc_telem_publish_truth(hc_telem *t, hinfcontact_truth_t *msg)
{
    if (t == NULL || msg == NULL) return -EINVAL;
    STAMP(t, HC_TELEM_TRUTH, msg);
    return finish(t, HC_TELEM_TRUTH, PUBLISH(t, hinfcontact_truth_t, HC_TELEM_CHANNEL_TRUTH, msg));
}

int hc_telem_publish_controller(hc_telem *t, hinfcontact_controller_t *msg)
{
    if (t == NULL || msg == NULL) return -EINVAL;
    STAMP(t, HC_TELEM_CONTROLLER, msg);
    return finish(t, HC_TELEM_CONTROLLER,
                  PUBLISH(t, hinfcontact_controller_t, HC_TELEM_CHANNEL_CONTROLLER, msg));
}

int hc_telem_publish_bus(hc_telem *t, hinfcontact_bus_t *msg)
{
    if (t == NULL || msg == NULL) return -EINVAL;
    STAMP(t, HC_TELEM_BUS, msg);
    return finish(t, HC_TELEM_BUS, PUBLISH(t, hinfcontact_bus_t, HC_TELEM_CHANNEL_BUS, msg));
}

hc_telem_counts hc_telem_get_counts(const hc_telem *t)
{
    hc_telem_counts zero = {{0}, {0}};
    return t ? t->counts : zero;
}

lcm_t *hc_telem_lcm(hc_telem *t)
{
    return t ? t->lcm : NULL;
}

uint64_t hc_telem_close(hc_telem *t, FILE *report)
{
    if (t == NULL) return 0;
    uint64_t failed = 0;
    if (t->log != NULL) {
        /* What is still buffered is written now: a failure here loses it, so it counts. */
        if (fflush(t->log->f) != 0 || ferror(t->log->f)) t->log_errors++;
        lcm_eventlog_destroy(t->log); /* fclose: nothing left to write */
        if (t->log_errors && report != NULL)
            fprintf(report, "telemetry: writing the log failed at close: the last messages are "
                            "LOST\n");
        failed += (uint64_t)t->log_errors;
    }
    for (int ch = 0; ch < HC_TELEM_NCHANNELS; ch++) {
        failed += t->counts.failed[ch];
        if (report != NULL && (t->counts.published[ch] || t->counts.failed[ch]))
            fprintf(report, "telemetry: %-13s %" PRIu64 " published, %" PRIu64 " failed%s\n",
                    channel_names[ch], t->counts.published[ch], t->counts.failed[ch],
                    t->counts.failed[ch] ? " (DROPPED: receivers missed these)" : "");
    }
    if (t->lcm != NULL) lcm_destroy(t->lcm);
    free(t);
    return failed;
}
