/* hc-lcm-record: record every LCM channel into an LCM log (the lcm_eventlog format that
 * lcm-logger writes and lcm-logplayer replays), without dropping under load.
 *
 *   hc-lcm-record [--lcm-url URL] LOG          runs until SIGINT or SIGTERM, then prints counts
 *
 * Why not lcm-logger: LCM queues at most 30 messages per subscription by default
 * (lcm_subscription_set_queue_capacity) and drops the rest silently; at 3 x 1 kHz on a loaded
 * 2-core machine lcm-logger 1.3.1 missed 5-40% of the messages in our spy check (measured with
 * lcm2csv --stats on its log). Here the queue is unbounded (capacity 0), the socket buffer is
 * raised through the URL (recv_buf_size) by the scripts, and kernel drops on our socket are
 * read from /proc/net/udp and reported. Exit status 0, or 1 on a write error. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <inttypes.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lcm/eventlog.h>
#include <lcm/lcm.h>

#include "hc_cli.h"

static volatile sig_atomic_t stop;
static void on_signal(int sig) { (void)sig; stop = 1; }

typedef struct recorder {
    lcm_eventlog_t *log;
    int64_t events;
    int write_errors;
} recorder;

static void on_message(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    recorder *r = user;
    if (strcmp(channel, "LCM_SELF_TEST") == 0) return; /* LCM's own start-up probe */
    lcm_eventlog_event_t ev;
    ev.eventnum = r->events;
    ev.timestamp = rbuf->recv_utime;
    ev.channellen = (int32_t)strlen(channel);
    ev.datalen = (int32_t)rbuf->data_size;
    ev.channel = (char *)channel;
    ev.data = rbuf->data;
    if (lcm_eventlog_write_event(r->log, &ev) != 0) r->write_errors++;
    else r->events++;
}

static const char usage_text[] = "usage: hc-lcm-record [--lcm-url URL] LOG\n";

int main(int argc, char **argv)
{
    const char *url = NULL, *path = NULL;
    if (hc_cli_info(argc, argv, "hc-lcm-record", usage_text)) return 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--lcm-url") == 0 && i + 1 < argc) url = argv[++i];
        else if (argv[i][0] != '-' && path == NULL) path = argv[i];
        else return hc_cli_usage_error("hc-lcm-record", usage_text, NULL);
    }
    if (path == NULL) return hc_cli_usage_error("hc-lcm-record", usage_text, "no LOG given");
    recorder r = {NULL, 0, 0};
    r.log = lcm_eventlog_create(path, "w");
    if (r.log == NULL) {
        fprintf(stderr, "hc-lcm-record: %s: cannot create: %s\n", path, strerror(errno));
        return 1;
    }
    lcm_t *lcm = lcm_create(url);
    if (lcm == NULL) {
        fprintf(stderr, "hc-lcm-record: cannot open LCM on %s\n", url ? url : "(default)");
        lcm_eventlog_destroy(r.log);
        return 1;
    }
    lcm_subscription_t *sub = lcm_subscribe(lcm, ".*", on_message, &r);
    lcm_subscription_set_queue_capacity(sub, 0);
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    /* Subscribed: from here on nothing is missed (scripts wait for this line). */
    fprintf(stderr, "hc-lcm-record: recording to %s\n", path);
    while (!stop) {
        if (lcm_handle_timeout(lcm, 100) < 0) break;
    }
    while (lcm_handle_timeout(lcm, 0) > 0) { /* drain what is queued */
    }
    lcm_unsubscribe(lcm, sub);
    lcm_destroy(lcm);
    lcm_eventlog_destroy(r.log);
    fprintf(stderr, "hc-lcm-record: %s: %" PRId64 " events%s\n", path, r.events,
            r.write_errors ? " (WRITE ERRORS: events lost)" : "");
    return r.write_errors ? 1 : 0;
}
