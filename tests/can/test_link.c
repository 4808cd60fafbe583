/* test_link.c: the SocketCAN link through a fake: an AF_UNIX SOCK_SEQPACKET pair carrying
 * struct can_frame records, the same datagram shape a CAN_RAW socket has. The peer side is
 * plain read/write of struct can_frame, independent of the link code. What needs a real CAN
 * stack (filters, SO_RXQ_OVFL, ENETDOWN) is left to the vcan suite. */
#define _GNU_SOURCE
#include <errno.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <cmocka.h>
#include <linux/can.h>

#include "hc_can_link.h"

static int64_t now_ns(int clk)
{
    struct timespec ts;
    clock_gettime(clk, &ts);
    return (int64_t)ts.tv_sec * 1000000000 + ts.tv_nsec;
}

static void pair(hc_can_link *l, int *peer)
{
    int sv[2];
    assert_int_equal(socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv), 0);
    assert_int_equal(hc_can_link_adopt_fd(l, sv[0], "fake0"), 0);
    *peer = sv[1];
}

static void test_missing_interface(void **st)
{
    hc_can_link l;
    uint32_t ids[1] = { 0x10 };
    (void)st;
    assert_int_equal(hc_can_link_open(&l, "hcnosuch0", ids, 1), -ENODEV);
    assert_int_equal(hc_can_link_fd(&l), -1);
    assert_int_equal(hc_can_link_open(&l, "this-name-is-too-long", ids, 1), -EINVAL);
    ids[0] = 0x800; /* not a standard ID */
    assert_int_equal(hc_can_link_open(&l, "lo", ids, 1), -EINVAL);
    assert_int_equal(hc_can_link_open(&l, "lo", NULL, 1), -EINVAL);
}

static void test_send(void **st)
{
    hc_can_link l;
    int peer;
    hc_can_frame f = { 0x123, 3, { 0x11, 0x22, 0x33 } };
    struct can_frame cf;
    (void)st;
    pair(&l, &peer);
    assert_int_equal(hc_can_link_send(&l, &f), 0);
    assert_int_equal(read(peer, &cf, sizeof cf), (ssize_t)sizeof cf);
    assert_int_equal(cf.can_id, 0x123);
    assert_int_equal(cf.can_dlc, 3);
    assert_int_equal(cf.data[0], 0x11);
    assert_int_equal(cf.data[2], 0x33);
    assert_int_equal(cf.data[3], 0); /* unused bytes zero */
    assert_int_equal(l.stats.tx_frames, 1);
    f.id = 0x800;
    assert_int_equal(hc_can_link_send(&l, &f), -EINVAL);
    f.id = 0x123;
    f.len = 9;
    assert_int_equal(hc_can_link_send(&l, &f), -EINVAL);
    hc_can_link_close(&l);
    assert_int_equal(hc_can_link_fd(&l), -1);
    close(peer);
}

static void test_recv_and_timeout(void **st)
{
    hc_can_link l;
    int peer;
    hc_can_frame f;
    struct can_frame cf;
    int64_t t = 0, t0, t1;
    (void)st;
    pair(&l, &peer);
    assert_int_equal(hc_can_link_recv(&l, &f, &t, 0), 0); /* nothing there */
    t0 = now_ns(CLOCK_MONOTONIC);
    assert_int_equal(hc_can_link_recv(&l, &f, &t, 30), 0);
    t1 = now_ns(CLOCK_MONOTONIC);
    assert_true(t1 - t0 >= 29000000); /* waited the timeout, not less */
    assert_true(t1 - t0 < 1000000000);
    memset(&cf, 0, sizeof cf);
    cf.can_id = 0x010;
    cf.can_dlc = 8;
    cf.data[0] = 0xAB;
    cf.data[7] = 0xCD;
    assert_int_equal(write(peer, &cf, sizeof cf), (ssize_t)sizeof cf);
    t0 = now_ns(CLOCK_REALTIME);
    assert_int_equal(hc_can_link_recv(&l, &f, &t, 100), 1);
    assert_int_equal(f.id, 0x010);
    assert_int_equal(f.len, 8);
    assert_int_equal(f.data[0], 0xAB);
    assert_int_equal(f.data[7], 0xCD);
    assert_true(t > t0 - 1000000000 && t < t0 + 1000000000); /* wall-clock ns */
    /* extended, RTR and error frames are skipped and counted, the next data frame comes */
    cf.can_id = 0x123 | CAN_EFF_FLAG;
    assert_int_equal(write(peer, &cf, sizeof cf), (ssize_t)sizeof cf);
    cf.can_id = 0x124 | CAN_RTR_FLAG;
    assert_int_equal(write(peer, &cf, sizeof cf), (ssize_t)sizeof cf);
    cf.can_id = CAN_ERR_FLAG | 0x4;
    assert_int_equal(write(peer, &cf, sizeof cf), (ssize_t)sizeof cf);
    cf.can_id = 0x7FF;
    cf.can_dlc = 0;
    assert_int_equal(write(peer, &cf, sizeof cf), (ssize_t)sizeof cf);
    assert_int_equal(hc_can_link_recv(&l, &f, NULL, 100), 1);
    assert_int_equal(f.id, 0x7FF);
    assert_int_equal(f.len, 0);
    assert_int_equal(l.stats.rx_ignored, 3);
    assert_int_equal(l.stats.rx_frames, 2);
    /* peer gone: the link is down, not a hang */
    close(peer);
    assert_int_equal(hc_can_link_recv(&l, &f, NULL, 1000), -ENETDOWN);
    hc_can_link_close(&l);
}

static void test_send_queue_full_never_blocks(void **st)
{
    hc_can_link l;
    int peer, i, r = 0, sz = 1;
    hc_can_frame f = { 0x020, 7, { 0 } };
    (void)st;
    pair(&l, &peer);
    assert_int_equal(setsockopt(l.fd, SOL_SOCKET, SO_SNDBUF, &sz, sizeof sz), 0);
    for (i = 0; i < 100000; ++i) {
        r = hc_can_link_send(&l, &f);
        if (r != 0) {
            break;
        }
    }
    assert_true(r == -EAGAIN || r == -ENOBUFS);
    assert_int_equal(l.stats.tx_full, 1);
    assert_true(l.stats.tx_frames > 0);
    r = hc_can_link_send(&l, &f);
    assert_true(r == -EAGAIN || r == -ENOBUFS);
    assert_int_equal(l.stats.tx_full, 2);
    hc_can_link_close(&l);
    close(peer);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_missing_interface),
        cmocka_unit_test(test_send),
        cmocka_unit_test(test_recv_and_timeout),
        cmocka_unit_test(test_send_queue_full_never_blocks),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
