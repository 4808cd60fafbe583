/* hc-lcm-follow: publish LCM logs live while they are being written. The host side of watching a
 * HIL run that runs in the QEMU VM (tests/vm/with-vcan): hostsim writes the run's LCM log
 * (run.lcm) onto the host's file system through 9p, and this tool, on the host, reads each
 * event as it lands and publishes its bytes unchanged on its channel, so `make spy` on the host
 * shows the run as it happens. The same works natively (hostsim/hil/hil.sh starts it either way).
 *
 *   hc-lcm-follow [--lcm-url URL] [--poll-ms MS] LOG...
 *     --lcm-url URL where to publish (default: $LCM_DEFAULT_URL or LCM's multicast)
 *     --poll-ms MS how often to look for new bytes at the end of a log (default 10)
 *
 * Every LOG is followed at once from when it appears (HIL runs write them one after the other
 * or, on several runners, at the same time), each read from its start. SIGINT/SIGTERM: read
 * what is left of every log, report each (a LOG that never appeared is named), then exit; the
 * tool also exits when no LOG is left to follow (each bad or not a log file). The logs must be
 * new: the caller removes old ones first.
 *
 * Events are parsed in lcm-logger's format (sync word 0xEDA1DA01, event number, time stamp,
 * channel and data lengths, all big-endian); a partial event at the end of the file waits for
 * its remaining bytes. A bad sync word stops that log with an error naming its byte offset.
 * Prints per log the events published and failed. Exit status 0; 1 when a publish failed or a
 * log was bad (also: a LOG that is not a regular file); 2 on usage errors.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <inttypes.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include <lcm/lcm.h>

#include "hc_cli.h"
#include "hc_input.h"

#define SYNC 0xEDA1DA01u
#define HEADER 28
#define BUF_SIZE (1 << 20) /* one event is below 1 KiB; the channel and data lengths are capped */

static volatile sig_atomic_t stop;
static void on_signal(int sig) { (void)sig; stop = 1; }

static const char usage_text[] = "usage: hc-lcm-follow [--lcm-url URL] [--poll-ms MS] LOG...\n";
static int usage(void) { return hc_cli_usage_error("hc-lcm-follow", usage_text, NULL); }

static uint32_t be32(const unsigned char *p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

typedef struct follower {
    const char *path;
    FILE *f;
    unsigned char *buf;
    size_t len;        /* unparsed bytes in buf */
    uint64_t offset;   /* file offset of buf[0] */
    uint64_t published, failed;
    int bad;
} follower;

/* Reads what the file has now and publishes every complete event. 0, or -1 on a bad log. */
static int pump(follower *fw, lcm_t *lcm)
{
    for (;;) {
        size_t n = fread(fw->buf + fw->len, 1, BUF_SIZE - fw->len, fw->f);
        fw->len += n;
        size_t pos = 0;
        while (fw->len - pos >= HEADER) {
            const unsigned char *h = fw->buf + pos;
            if (be32(h) != SYNC) {
                fprintf(stderr, "hc-lcm-follow: %s: byte %" PRIu64 ": no event sync word: log is "
                                "not in lcm-logger's format or damaged; not followed further\n",
                        fw->path, fw->offset + pos);
                fw->bad = 1;
                return -1;
            }
            uint32_t clen = be32(h + 20), dlen = be32(h + 24);
            if (clen == 0 || clen > 255 || dlen > BUF_SIZE / 2) {
                fprintf(stderr, "hc-lcm-follow: %s: byte %" PRIu64 ": channel length %" PRIu32
                                ", data length %" PRIu32 ": not a valid event; not followed further\n",
                        fw->path, fw->offset + pos, clen, dlen);
                fw->bad = 1;
                return -1;
            }
            if (fw->len - pos < HEADER + (size_t)clen + dlen) break; /* the rest is on its way */
            char channel[256];
            memcpy(channel, h + HEADER, clen);
            channel[clen] = '\0';
            if (lcm_publish(lcm, channel, h + HEADER + clen, dlen) == 0)
                fw->published++;
            else
                fw->failed++;
            pos += HEADER + (size_t)clen + dlen;
        }
        memmove(fw->buf, fw->buf + pos, fw->len - pos);
        fw->len -= pos;
        fw->offset += pos;
        if (n == 0) {
            if (ferror(fw->f)) {
                fprintf(stderr, "hc-lcm-follow: %s: read error: %s\n", fw->path, strerror(errno));
                fw->bad = 1;
                return -1;
            }
            clearerr(fw->f); /* at the end for now: the writer may append more */
            return 0;
        }
    }
}

static void finish(follower *fw)
{
    if (fw->f == NULL) return;
    if (fw->len > 0 && !fw->bad)
        fprintf(stderr, "hc-lcm-follow: %s: %zu bytes of an incomplete last event ignored\n",
                fw->path, fw->len);
    fprintf(stderr, "hc-lcm-follow: %s: %" PRIu64 " events published, %" PRIu64 " failed\n",
            fw->path, fw->published, fw->failed);
    fclose(fw->f);
    fw->f = NULL;
}

static void sleep_ms(long ms)
{
    struct timespec ts = {ms / 1000, (ms % 1000) * 1000000L};
    nanosleep(&ts, NULL);
}

int main(int argc, char **argv)
{
    const char *url = NULL;
    long poll_ms = 10;
    int i = 1;
    if (hc_cli_info(argc, argv, "hc-lcm-follow", usage_text)) return 0;
    for (; i < argc && strncmp(argv[i], "--", 2) == 0; i += 2) {
        if (strcmp(argv[i], "--") == 0) {
            i--;
            break;
        }
        if (i + 1 >= argc) return usage();
        if (strcmp(argv[i], "--lcm-url") == 0) {
            url = argv[i + 1];
        } else if (strcmp(argv[i], "--poll-ms") == 0) {
            char *end;
            poll_ms = strtol(argv[i + 1], &end, 10);
            if (*end || poll_ms < 1 || poll_ms > 10000) return usage();
        } else {
            return usage();
        }
    }
    if (i < argc && strcmp(argv[i], "--") == 0) i++;
    int nlogs = argc - i;
    if (nlogs < 1) return usage();
    char **logs = argv + i;

    lcm_t *lcm = lcm_create(url);
    if (lcm == NULL) {
        fprintf(stderr, "hc-lcm-follow: cannot open LCM on %s\n", url ? url : "(default URL)");
        return 1;
    }
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);

    follower *fws = calloc((size_t)nlogs, sizeof *fws);
    if (fws == NULL) return 1;
    int bad = 0;
    uint64_t failed = 0;
    int closed = 0; /* logs not followed further: bad, or not a log file */
    for (;;) {
        const int last = stop; /* one more full pass after the signal */
        for (int j = 0; j < nlogs; j++) {
            follower *fw = &fws[j];
            if (fw->path != NULL && fw->f == NULL) continue; /* skipped */
            if (fw->f == NULL) {
                const int orc = hc_input_fopen(logs[j], &fw->f);
                if (orc == -ENOENT) continue; /* not there (yet) */
                fw->path = logs[j];
                if (orc < 0) { /* there, but not a log file we can follow */
                    fprintf(stderr, "hc-lcm-follow: %s: %s; skipped\n", fw->path, hc_input_strerror(orc));
                    fw->f = NULL;
                    bad = 1;
                    closed++;
                    continue;
                }
                fw->buf = malloc(BUF_SIZE);
                if (fw->buf == NULL) return 1;
            }
            if (!fw->bad && pump(fw, lcm) < 0) closed++;
        }
        if (last || closed == nlogs) break; /* signalled, or nothing left to follow */
        sleep_ms(poll_ms);
    }
    for (int j = 0; j < nlogs; j++) {
        follower *fw = &fws[j];
        if (fw->path == NULL) fprintf(stderr, "hc-lcm-follow: %s never appeared; skipped\n", logs[j]);
        if (fw->f == NULL) continue;
        bad |= fw->bad;
        failed += fw->failed;
        finish(fw);
        free(fw->buf);
    }
    free(fws);
    lcm_destroy(lcm);
    if (failed)
        fprintf(stderr, "hc-lcm-follow: %" PRIu64 " publishes FAILED: a viewer missed them (the "
                        "logs are complete)\n", failed);
    return (bad || failed) ? 1 : 0;
}
