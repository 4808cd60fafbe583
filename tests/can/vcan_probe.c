/* vcan_probe.c: drives the SocketCAN link and the candump logger on a real interface for the
 * vcan suite (tests/can/vcan_inner.sh), with can-utils' cansend/candump/canplayer/cangen as the
 * independent peers. Commands:
 *   vcan_probe recv IF TIMEOUT_MS MAX [ID...]   print received frames as candump lines (ID
 *                                               filters via CAN_RAW_FILTER), then a stats line
 *   vcan_probe send IF ID#DATA...               send frames; print "send <rc>" per frame
 *   vcan_probe log IF PATH TIMEOUT_MS MAX       log received frames to PATH with the logger
 *   vcan_probe flood IF READY GO RCVBUF         small receive buffer; touch READY, wait for GO
 *                                               to exist, drain up to a 7FF# sentinel frame,
 *                                               print the stats line
 * Exit status 0 unless the link could not be opened (then the -errno is printed). */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "hc_can_link.h"
#include "hc_candump.h"

static int open_link(hc_can_link *l, const char *ifname, int n, char **ids)
{
    uint32_t v[64];
    int i, r;
    for (i = 0; i < n && i < 64; ++i) {
        v[i] = (uint32_t)strtoul(ids[i], NULL, 16);
    }
    r = hc_can_link_open(l, ifname, v, (size_t)n);
    if (r < 0) {
        printf("open %d (%s)\n", r, strerror(-r));
    }
    return r;
}

static void print_stats(const hc_can_link *l)
{
    printf("stats rx=%llu drops=%llu ignored=%llu tx=%llu tx_full=%llu tx_down=%llu\n",
           (unsigned long long)l->stats.rx_frames, (unsigned long long)l->stats.rx_kernel_drops,
           (unsigned long long)l->stats.rx_ignored, (unsigned long long)l->stats.tx_frames,
           (unsigned long long)l->stats.tx_full, (unsigned long long)l->stats.tx_down);
}

static int64_t now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (int64_t)ts.tv_sec * 1000000000 + ts.tv_nsec;
}

int main(int argc, char **argv)
{
    hc_can_link l;
    hc_can_frame f;
    int64_t t;
    int i, r;
    setvbuf(stdout, NULL, _IOLBF, 0);
    if (argc >= 5 && strcmp(argv[1], "recv") == 0) {
        int timeout = atoi(argv[3]), max = atoi(argv[4]), got = 0;
        char line[HC_CANDUMP_LINE_MAX];
        if (open_link(&l, argv[2], argc - 5, argv + 5) < 0) {
            return 1;
        }
        printf("ready\n");
        while (got < max && (r = hc_can_link_recv(&l, &f, &t, timeout)) == 1) {
            int64_t skew = t - now_ns();
            hc_candump_format(line, sizeof line, t, argv[2], &f);
            fputs(line, stdout);
            if (skew > 0 || skew < -1000000000) {
                printf("timestamp %lld ns away from now\n", (long long)skew);
            }
            ++got;
        }
        if (got < max) {
            printf("recv %d\n", r);
        }
        print_stats(&l);
        return 0;
    }
    if (argc >= 4 && strcmp(argv[1], "send") == 0) {
        if (open_link(&l, argv[2], 0, NULL) < 0) {
            return 1;
        }
        for (i = 3; i < argc; ++i) {
            char line[128];
            hc_candump_rec rec;
            snprintf(line, sizeof line, "(0.000000) x %s", argv[i]);
            if (hc_candump_parse(line, strlen(line), &rec) != 0) {
                printf("bad frame %s\n", argv[i]);
                return 2;
            }
            r = hc_can_link_send(&l, &rec.frame);
            printf("send %d\n", r);
        }
        print_stats(&l);
        return 0;
    }
    if (argc == 6 && strcmp(argv[1], "log") == 0) {
        hc_candump_log lg;
        int timeout = atoi(argv[4]), max = atoi(argv[5]), got = 0;
        if (open_link(&l, argv[2], 0, NULL) < 0) {
            return 1;
        }
        if ((r = hc_candump_open(&lg, argv[3], argv[2])) < 0) {
            printf("log open %d\n", r);
            return 1;
        }
        printf("ready\n");
        while (got < max && hc_can_link_recv(&l, &f, &t, timeout) == 1) {
            hc_candump_write(&lg, t, &f);
            ++got;
        }
        hc_candump_close(&lg);
        printf("logged %d\n", got);
        return 0;
    }
    if (argc == 6 && strcmp(argv[1], "flood") == 0) {
        int sz = atoi(argv[5]);
        if (open_link(&l, argv[2], 0, NULL) < 0) {
            return 1;
        }
        setsockopt(hc_can_link_fd(&l), SOL_SOCKET, SO_RCVBUF, &sz, sizeof sz);
        close(open(argv[3], O_WRONLY | O_CREAT, 0644));
        while (access(argv[4], F_OK) != 0) {
            usleep(10000);
        }
        while (hc_can_link_recv(&l, &f, &t, 5000) == 1 && f.id != 0x7FFu) {
        }
        print_stats(&l);
        return 0;
    }
    fprintf(stderr, "usage: see the comment at the top of tests/can/vcan_probe.c\n");
    return 2;
}
