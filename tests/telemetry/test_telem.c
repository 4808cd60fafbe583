/* test_telem.c: the publisher library hc_telem over LCM's memq:// provider (deterministic,
 * in-process): what is published arrives decoded and unchanged on its channel, sequence numbers
 * count 0, 1, 2 per channel, utime is stamped only when 0, and publish failures are counted,
 * returned and reported, never hidden. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <cmocka.h>

#include "hc_telem.h"

typedef struct received {
    int n_truth, n_ctl, n_bus;
    hinfcontact_truth_t truth[4];
    hinfcontact_controller_t ctl[4];
    hinfcontact_bus_t bus[4];
    char truth_channel[32];
} received;

static void on_truth(const lcm_recv_buf_t *rbuf, const char *channel,
                     const hinfcontact_truth_t *msg, void *user)
{
    (void)rbuf;
    received *r = user;
    if (r->n_truth < 4) r->truth[r->n_truth] = *msg;
    r->n_truth++;
    snprintf(r->truth_channel, sizeof r->truth_channel, "%s", channel);
}
static void on_ctl(const lcm_recv_buf_t *rbuf, const char *channel,
                   const hinfcontact_controller_t *msg, void *user)
{
    (void)rbuf; (void)channel;
    received *r = user;
    if (r->n_ctl < 4) r->ctl[r->n_ctl] = *msg;
    r->n_ctl++;
}
static void on_bus(const lcm_recv_buf_t *rbuf, const char *channel, const hinfcontact_bus_t *msg,
                   void *user)
{
    (void)rbuf; (void)channel;
    received *r = user;
    if (r->n_bus < 4) r->bus[r->n_bus] = *msg;
    r->n_bus++;
}

static void drain(lcm_t *lcm)
{
    while (lcm_handle_timeout(lcm, 0) > 0) {
    }
}

static void publishes_every_channel_over_memq(void **state)
{
    (void)state;
    hc_telem *t = NULL;
    assert_int_equal(hc_telem_open(&t, "memq://"), 0);
    assert_non_null(t);
    received r;
    memset(&r, 0, sizeof r);
    lcm_t *lcm = hc_telem_lcm(t);
    /* kept and unsubscribed below: lcm_destroy does not free the typed subscriptions (LSan) */
    hinfcontact_truth_t_subscription_t *s_truth =
        hinfcontact_truth_t_subscribe(lcm, HC_TELEM_CHANNEL_TRUTH, on_truth, &r);
    hinfcontact_controller_t_subscription_t *s_ctl =
        hinfcontact_controller_t_subscribe(lcm, HC_TELEM_CHANNEL_CONTROLLER, on_ctl, &r);
    hinfcontact_bus_t_subscription_t *s_bus = hinfcontact_bus_t_subscribe(lcm, HC_TELEM_CHANNEL_BUS, on_bus, &r);
    assert_non_null(s_truth);
    assert_non_null(s_ctl);
    assert_non_null(s_bus);

    int64_t before = hc_telem_now_us();
    for (int k = 0; k < 3; k++) {
        hinfcontact_truth_t tr;
        memset(&tr, 0, sizeof tr);
        tr.seq = 999; /* overwritten by the library */
        tr.step = k;
        tr.t_s = 0.001 * k;
        tr.f_contact_n[1] = -10.0 - k;
        tr.in_contact = (int8_t)(k & 1);
        assert_int_equal(hc_telem_publish_truth(t, &tr), 0);
        assert_int_equal(tr.seq, k);
    }
    int64_t after = hc_telem_now_us();
    hinfcontact_controller_t c;
    memset(&c, 0, sizeof c);
    c.utime = 1700000000123456LL; /* kept: not 0 */
    c.tau_nm[0] = 1.25;
    c.mode = 2;
    assert_int_equal(hc_telem_publish_controller(t, &c), 0);
    hinfcontact_bus_t b;
    memset(&b, 0, sizeof b);
    b.n_ids = 1; b.id[0] = 0x10; b.frames_per_s[0] = 1000.0;
    assert_int_equal(hc_telem_publish_bus(t, &b), 0);
    assert_int_equal(hc_telem_publish_bus(t, &b), 0);
    drain(lcm);

    assert_int_equal(r.n_truth, 3);
    assert_string_equal(r.truth_channel, "HC_TRUTH");
    for (int k = 0; k < 3; k++) {
        assert_int_equal(r.truth[k].seq, k);
        assert_int_equal(r.truth[k].step, k);
        assert_true(r.truth[k].f_contact_n[1] == -10.0 - k);
        assert_int_equal(r.truth[k].in_contact, k & 1);
        assert_true(r.truth[k].utime >= before && r.truth[k].utime <= after);
    }
    assert_int_equal(r.n_ctl, 1);
    assert_int_equal(r.ctl[0].seq, 0);
    assert_int_equal(r.ctl[0].utime, 1700000000123456LL);
    assert_true(r.ctl[0].tau_nm[0] == 1.25);
    assert_int_equal(r.ctl[0].mode, 2);
    assert_int_equal(r.n_bus, 2);
    assert_int_equal(r.bus[0].seq, 0);
    assert_int_equal(r.bus[1].seq, 1);
    assert_int_equal(r.bus[1].id[0], 0x10);

    hc_telem_counts n = hc_telem_get_counts(t);
    assert_int_equal(n.published[HC_TELEM_TRUTH], 3);
    assert_int_equal(n.published[HC_TELEM_CONTROLLER], 1);
    assert_int_equal(n.published[HC_TELEM_BUS], 2);
    for (int ch = 0; ch < HC_TELEM_NCHANNELS; ch++) assert_int_equal(n.failed[ch], 0);

    char *text = NULL;
    size_t len = 0;
    FILE *rep = open_memstream(&text, &len);
    assert_non_null(rep);
    assert_int_equal(hinfcontact_truth_t_unsubscribe(lcm, s_truth), 0);
    assert_int_equal(hinfcontact_controller_t_unsubscribe(lcm, s_ctl), 0);
    assert_int_equal(hinfcontact_bus_t_unsubscribe(lcm, s_bus), 0);
    assert_int_equal(hc_telem_close(t, rep), 0);
    fclose(rep);
    assert_non_null(strstr(text, "telemetry: HC_TRUTH      3 published, 0 failed\n"));
    assert_non_null(strstr(text, "telemetry: HC_CONTROLLER 1 published, 0 failed\n"));
    assert_non_null(strstr(text, "telemetry: HC_BUS        2 published, 0 failed\n"));
    free(text);
}

/* A log opened for reading refuses publishes: each one is counted, the seq still advances (a
 * receiver would see the gap), close returns the total and the report says DROPPED. */
static void failures_are_counted_and_reported(void **state)
{
    (void)state;
    char path[] = "/tmp/hc_telem_test_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    { /* a valid log (LCM refuses to open an empty one) to open read-only */
        lcm_eventlog_t *log = lcm_eventlog_create(path, "w");
        assert_non_null(log);
        char chan[] = "X", data[] = "y";
        lcm_eventlog_event_t ev = {0, 1, 1, 1, chan, data};
        assert_int_equal(lcm_eventlog_write_event(log, &ev), 0);
        lcm_eventlog_destroy(log);
    }
    char url[128];
    snprintf(url, sizeof url, "file://%s?mode=r", path);
    hc_telem *t = NULL;
    assert_int_equal(hc_telem_open(&t, url), 0);
    hinfcontact_truth_t tr;
    memset(&tr, 0, sizeof tr);
    assert_int_equal(hc_telem_publish_truth(t, &tr), -EIO);
    assert_int_equal(tr.seq, 0);
    assert_int_equal(hc_telem_publish_truth(t, &tr), -EIO);
    assert_int_equal(tr.seq, 1);
    hinfcontact_bus_t b;
    memset(&b, 0, sizeof b);
    assert_int_equal(hc_telem_publish_bus(t, &b), -EIO);
    hc_telem_counts n = hc_telem_get_counts(t);
    assert_int_equal(n.failed[HC_TELEM_TRUTH], 2);
    assert_int_equal(n.failed[HC_TELEM_BUS], 1);
    assert_int_equal(n.published[HC_TELEM_TRUTH], 0);

    char *text = NULL;
    size_t len = 0;
    FILE *rep = open_memstream(&text, &len);
    assert_int_equal(hc_telem_close(t, rep), 3);
    fclose(rep);
    assert_non_null(strstr(text, "HC_TRUTH      0 published, 2 failed (DROPPED"));
    assert_non_null(strstr(text, "HC_BUS        0 published, 1 failed (DROPPED"));
    assert_null(strstr(text, "HC_CONTROLLER")); /* nothing published there: no line */
    free(text);
    unlink(path);
}

/* Bytes in the file now (what a follower of the file can read). */
static long file_size(const char *path)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    assert_int_equal(fseek(f, 0, SEEK_END), 0);
    long n = ftell(f);
    fclose(f);
    return n;
}

static void sleep_us(long us)
{
    struct timespec ts = {us / 1000000, (us % 1000000) * 1000};
    nanosleep(&ts, NULL);
}

/* file://PATH?mode=w: hc_telem writes the log itself. The events read back with LCM's own
 * reader are the messages published, in order, on their channels; the file holds them before
 * close once HC_TELEM_LOG_FLUSH_US has passed (a follower sees the run live). */
static void writes_a_log_flushed_for_followers(void **state)
{
    (void)state;
    char path[] = "/tmp/hc_telem_log_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    char url[128];
    snprintf(url, sizeof url, "file://%s?mode=w", path);
    hc_telem *t = NULL;
    assert_int_equal(hc_telem_open(&t, url), 0);
    assert_null(hc_telem_lcm(t));
    hinfcontact_truth_t tr;
    memset(&tr, 0, sizeof tr);
    tr.utime = 1234;
    tr.t_s = 0.25;
    tr.fz_peak_n = 10.0 / 3.0;
    assert_int_equal(hc_telem_publish_truth(t, &tr), 0);
    sleep_us(2 * HC_TELEM_LOG_FLUSH_US);
    hinfcontact_bus_t b;
    memset(&b, 0, sizeof b);
    b.utime = 5678;
    b.n_ids = 16;
    b.id[15] = 0x7ff;
    assert_int_equal(hc_telem_publish_bus(t, &b), 0);
    /* both events are in the file now, before close: 28-byte header + channel + data each */
    long expect = 28 + 8 + hinfcontact_truth_t_encoded_size(&tr) + 28 + 6 +
                  hinfcontact_bus_t_encoded_size(&b);
    assert_int_equal(file_size(path), expect);
    tr.utime = 0; /* stamped now */
    assert_int_equal(hc_telem_publish_truth(t, &tr), 0);
    assert_int_equal(hc_telem_close(t, NULL), 0);

    lcm_eventlog_t *log = lcm_eventlog_create(path, "r");
    assert_non_null(log);
    const char *chans[3] = {"HC_TRUTH", "HC_BUS", "HC_TRUTH"};
    for (int k = 0; k < 3; k++) {
        lcm_eventlog_event_t *ev = lcm_eventlog_read_next_event(log);
        assert_non_null(ev);
        assert_int_equal(ev->eventnum, k);
        assert_string_equal(ev->channel, chans[k]);
        if (k == 1) {
            hinfcontact_bus_t got;
            assert_int_equal(hinfcontact_bus_t_decode(ev->data, 0, ev->datalen, &got), ev->datalen);
            assert_int_equal(got.utime, 5678);
            assert_int_equal(got.seq, 0);
            assert_int_equal(got.id[15], 0x7ff);
        } else {
            hinfcontact_truth_t got;
            assert_int_equal(hinfcontact_truth_t_decode(ev->data, 0, ev->datalen, &got), ev->datalen);
            assert_int_equal(got.seq, k / 2);
            assert_true(got.fz_peak_n == 10.0 / 3.0);
            if (k == 0) assert_int_equal(got.utime, 1234);
            else assert_true(got.utime > 1600000000000000LL); /* the wall clock, 2020 or later */
            hinfcontact_truth_t_decode_cleanup(&got);
        }
        lcm_eventlog_free_event(ev);
    }
    assert_null(lcm_eventlog_read_next_event(log));
    lcm_eventlog_destroy(log);
    unlink(path);
}

/* A log whose writes fail (/dev/full: ENOSPC at the flush) counts the failures. */
static void log_write_failures_are_counted(void **state)
{
    (void)state;
    hc_telem *t = NULL;
    assert_int_equal(hc_telem_open(&t, "file:///dev/full?mode=w"), 0);
    hinfcontact_truth_t tr;
    memset(&tr, 0, sizeof tr);
    sleep_us(2 * HC_TELEM_LOG_FLUSH_US);
    assert_int_equal(hc_telem_publish_truth(t, &tr), -EIO); /* flushed now: ENOSPC */
    assert_int_equal(hc_telem_get_counts(t).failed[HC_TELEM_TRUTH], 1);
    char *text = NULL;
    size_t len = 0;
    FILE *rep = open_memstream(&text, &len);
    assert_true(hc_telem_close(t, rep) >= 1);
    fclose(rep);
    assert_non_null(strstr(text, "HC_TRUTH      0 published, 1 failed (DROPPED"));
    free(text);
    assert_int_equal(hc_telem_open(&t, "file:///nonexistent/dir/x.lcm?mode=w"), -EIO);
    assert_null(t);
}

static void bad_arguments(void **state)
{
    (void)state;
    assert_int_equal(hc_telem_open(NULL, "memq://"), -EINVAL);
    hc_telem *t = (hc_telem *)&t;
    assert_int_equal(hc_telem_open(&t, "nosuchprovider://x"), -EIO);
    assert_null(t);
    assert_int_equal(hc_telem_open(&t, "file:///nonexistent/dir/x.lcm?mode=r"), -EIO);
    assert_int_equal(hc_telem_publish_truth(NULL, NULL), -EINVAL);
    assert_int_equal(hc_telem_close(NULL, stderr), 0);
    assert_string_equal(hc_telem_channel_name(HC_TELEM_BUS), "HC_BUS");
    assert_string_equal(hc_telem_channel_name((hc_telem_channel)7), "?");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(publishes_every_channel_over_memq),
        cmocka_unit_test(failures_are_counted_and_reported),
        cmocka_unit_test(writes_a_log_flushed_for_followers),
        cmocka_unit_test(log_write_failures_are_counted),
        cmocka_unit_test(bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
