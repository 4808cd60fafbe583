/* hc_telem.c: see hc_telem.h. */
#define _POSIX_C_SOURCE 200809L
#include "hc_telem.h"

#include <errno.h>
#include <inttypes.h>
#include <stdlib.h>
#include <time.h>

struct hc_telem {
    lcm_t *lcm;
    int64_t next_seq[HC_TELEM_NCHANNELS];
    hc_telem_counts counts;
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

int hc_telem_publish_truth(hc_telem *t, hinfcontact_truth_t *msg)
{
    if (t == NULL || msg == NULL) return -EINVAL;
    STAMP(t, HC_TELEM_TRUTH, msg);
    return finish(t, HC_TELEM_TRUTH,
                  hinfcontact_truth_t_publish(t->lcm, HC_TELEM_CHANNEL_TRUTH, msg));
}

int hc_telem_publish_controller(hc_telem *t, hinfcontact_controller_t *msg)
{
    if (t == NULL || msg == NULL) return -EINVAL;
    STAMP(t, HC_TELEM_CONTROLLER, msg);
    return finish(t, HC_TELEM_CONTROLLER,
                  hinfcontact_controller_t_publish(t->lcm, HC_TELEM_CHANNEL_CONTROLLER, msg));
}

int hc_telem_publish_bus(hc_telem *t, hinfcontact_bus_t *msg)
{
    if (t == NULL || msg == NULL) return -EINVAL;
    STAMP(t, HC_TELEM_BUS, msg);
    return finish(t, HC_TELEM_BUS,
                  hinfcontact_bus_t_publish(t->lcm, HC_TELEM_CHANNEL_BUS, msg));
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
    for (int ch = 0; ch < HC_TELEM_NCHANNELS; ch++) {
        failed += t->counts.failed[ch];
        if (report != NULL && (t->counts.published[ch] || t->counts.failed[ch]))
            fprintf(report, "telemetry: %-13s %" PRIu64 " published, %" PRIu64 " failed%s\n",
                    channel_names[ch], t->counts.published[ch], t->counts.failed[ch],
                    t->counts.failed[ch] ? " (DROPPED: receivers missed these)" : "");
    }
    lcm_destroy(t->lcm);
    free(t);
    return failed;
}
