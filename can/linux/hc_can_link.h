/* hc_can_link.h: the SocketCAN link used by hostsim and the Linux firmware. The only code that
 * includes Linux CAN headers is hc_can_link.c; this header does not, so callers stay portable.
 *
 * Contract:
 *  - hc_can_link_open(): non-blocking CAN_RAW socket bound to a named interface, kernel filters
 *    (CAN_RAW_FILTER) passing exactly the standard IDs asked for (n_ids == 0: every standard
 *    data frame), SO_RXQ_OVFL drop counting, SO_TIMESTAMPNS receive timestamps, own frames not
 *    looped back to this socket. Returns 0 or -errno: -ENODEV when the interface does not exist
 *    (the caller prints "no CAN interface <name>"), -EAFNOSUPPORT when the kernel has no CAN,
 *    -EINVAL for bad arguments.
 *  - hc_can_link_send(): never blocks. 0 when queued; -EAGAIN / -ENOBUFS when the transmit
 *    queue is full (counted in stats.tx_full, the frame is dropped); -ENETDOWN when the
 *    interface is down (counted in stats.tx_down); other -errno.
 *  - hc_can_link_recv(): waits up to timeout_ms (0: poll once, < 0: forever) for one frame.
 *    1 = got one (id, len, data, kernel receive time in ns since the epoch), 0 = timeout,
 *    -ENETDOWN = interface down, other -errno. Frames the kernel dropped because our receive
 *    queue was full are added to stats.rx_kernel_drops (from SO_RXQ_OVFL; the kernel reports its
 *    running total with each frame it queues, so drops show up with the first frame received
 *    after them). Error frames, RTR,
 *    extended and CAN FD frames are counted in stats.rx_ignored and skipped.
 *  - hc_can_link_fd() gives the descriptor for the caller's poll() loop (POLLIN).
 * The struct is caller-owned; no allocation.
 */
#ifndef HC_CAN_LINK_H
#define HC_CAN_LINK_H

#include <stddef.h>
#include <stdint.h>

#include "hc_can_msgs.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct hc_can_link_stats {
    uint64_t rx_frames;
    uint64_t tx_frames;
    uint64_t tx_full;         /* -EAGAIN / -ENOBUFS on send: frame dropped, loop not blocked */
    uint64_t tx_down;         /* -ENETDOWN on send */
    uint64_t rx_kernel_drops; /* SO_RXQ_OVFL: frames the kernel dropped for this socket */
    uint64_t rx_ignored;      /* error/RTR/extended/FD frames skipped */
} hc_can_link_stats;

typedef struct hc_can_link {
    int fd;                   /* -1 when closed */
    int ifindex;
    char ifname[16];
    uint32_t ovfl_last;       /* last SO_RXQ_OVFL value seen */
    int ovfl_seen;
    hc_can_link_stats stats;
} hc_can_link;

int hc_can_link_open(hc_can_link *l, const char *ifname, const uint32_t *ids, size_t n_ids);
/* Adopt an already-open datagram socket carrying struct can_frame records (tests use an
 * AF_UNIX SOCK_SEQPACKET pair as a fake CAN socket). Sets O_NONBLOCK. 0 or -errno. */
int hc_can_link_adopt_fd(hc_can_link *l, int fd, const char *name);
int hc_can_link_fd(const hc_can_link *l);
int hc_can_link_send(hc_can_link *l, const hc_can_frame *f);
int hc_can_link_recv(hc_can_link *l, hc_can_frame *f, int64_t *t_ns, int timeout_ms);
void hc_can_link_close(hc_can_link *l);

#ifdef __cplusplus
}
#endif

#endif
