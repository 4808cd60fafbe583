/* hc_can_link.c: SocketCAN raw link (see hc_can_link.h). The only file of the project that
 * includes Linux CAN headers; every function returns -errno on failure. */
#define _GNU_SOURCE
#include "hc_can_link.h"

#include <errno.h>
#include <fcntl.h>
#include <net/if.h>
#include <poll.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/raw.h>

#define MAX_FILTERS 64u

static void link_reset(hc_can_link *l)
{
    memset(l, 0, sizeof *l);
    l->fd = -1;
}

static int copy_name(hc_can_link *l, const char *name)
{
    size_t n = strlen(name);
    if (n == 0 || n >= sizeof l->ifname) {
        return -EINVAL;
    }
    memcpy(l->ifname, name, n + 1);
    return 0;
}

int hc_can_link_open(hc_can_link *l, const char *ifname, const uint32_t *ids, size_t n_ids)
{
    struct can_filter filt[MAX_FILTERS];
    struct sockaddr_can addr;
    unsigned ifindex;
    int fd, one = 1, err;
    size_t i;
    if (!l) {
        return -EINVAL;
    }
    link_reset(l);
    if (!ifname || copy_name(l, ifname) < 0 || n_ids > MAX_FILTERS || (n_ids && !ids)) {
        return -EINVAL;
    }
    for (i = 0; i < n_ids; ++i) {
        if (ids[i] > CAN_SFF_MASK) {
            return -EINVAL;
        }
        filt[i].can_id = ids[i];
        /* exact standard ID, data frames only: EFF and RTR flags must be clear */
        filt[i].can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
    }
    if (n_ids == 0) {
        filt[0].can_id = 0;
        filt[0].can_mask = CAN_EFF_FLAG | CAN_RTR_FLAG;
        n_ids = 1;
    }
    ifindex = if_nametoindex(ifname);
    if (ifindex == 0) {
        return -ENODEV;
    }
    fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
    if (fd < 0) {
        return -errno;
    }
    if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filt,
                   (socklen_t)(n_ids * sizeof filt[0])) < 0 ||
        setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one) < 0 ||
        setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one) < 0) {
        err = -errno;
        close(fd);
        return err;
    }
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = (int)ifindex;
    if (bind(fd, (struct sockaddr *)&addr, sizeof addr) < 0) {
        err = -errno;
        close(fd);
        return err;
    }
    l->fd = fd;
    l->ifindex = (int)ifindex;
    return 0;
}

int hc_can_link_adopt_fd(hc_can_link *l, int fd, const char *name)
{
    int fl;
    if (!l) {
        return -EINVAL;
    }
    link_reset(l);
    if (fd < 0 || !name || copy_name(l, name) < 0) {
        return -EINVAL;
    }
    fl = fcntl(fd, F_GETFL);
    if (fl < 0 || fcntl(fd, F_SETFL, fl | O_NONBLOCK) < 0) {
        return -errno;
    }
    l->fd = fd;
    return 0;
}

int hc_can_link_fd(const hc_can_link *l)
{
    return l ? l->fd : -1;
}

int hc_can_link_send(hc_can_link *l, const hc_can_frame *f)
{
    struct can_frame cf;
    ssize_t n;
    if (!l || l->fd < 0 || !f || f->id > CAN_SFF_MASK || f->len > 8u) {
        return -EINVAL;
    }
    memset(&cf, 0, sizeof cf);
    cf.can_id = f->id;
    cf.can_dlc = f->len;
    memcpy(cf.data, f->data, f->len); /* bytes to bytes: already serialized */
    n = write(l->fd, &cf, sizeof cf);
    if (n == (ssize_t)sizeof cf) {
        l->stats.tx_frames++;
        return 0;
    }
    if (n >= 0) {
        return -EIO;
    }
    switch (errno) {
    case EAGAIN:
#if EWOULDBLOCK != EAGAIN
    case EWOULDBLOCK:
#endif
    case ENOBUFS:
        l->stats.tx_full++;
        return -errno;
    case ENETDOWN:
        l->stats.tx_down++;
        return -ENETDOWN;
    default:
        return -errno;
    }
}

static int64_t mono_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000 + ts.tv_nsec / 1000000;
}

static int64_t real_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (int64_t)ts.tv_sec * 1000000000 + ts.tv_nsec;
}

/* One non-blocking read: 1 frame, 0 nothing there, 2 skipped (not ours), < 0 error. */
static int read_one(hc_can_link *l, hc_can_frame *f, int64_t *t_ns)
{
    struct can_frame cf;
    struct iovec iov = { &cf, sizeof cf };
    union {
        char buf[CMSG_SPACE(sizeof(struct timespec)) + CMSG_SPACE(sizeof(uint32_t))];
        struct cmsghdr align;
    } ctl;
    struct msghdr msg;
    struct cmsghdr *c;
    int64_t ts = -1;
    ssize_t n;
    memset(&msg, 0, sizeof msg);
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = ctl.buf;
    msg.msg_controllen = sizeof ctl.buf;
    n = recvmsg(l->fd, &msg, MSG_DONTWAIT);
    if (n < 0) {
        if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) {
            return 0;
        }
        return -errno;
    }
    for (c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c)) {
        if (c->cmsg_level != SOL_SOCKET) {
            continue;
        }
        if (c->cmsg_type == SCM_TIMESTAMPNS) {
            struct timespec t;
            memcpy(&t, CMSG_DATA(c), sizeof t);
            ts = (int64_t)t.tv_sec * 1000000000 + t.tv_nsec;
        } else if (c->cmsg_type == SO_RXQ_OVFL) {
            uint32_t total;
            memcpy(&total, CMSG_DATA(c), sizeof total);
            /* the kernel's running total of drops on this socket, from 0 at open */
            l->stats.rx_kernel_drops += (uint32_t)(total - (l->ovfl_seen ? l->ovfl_last : 0u));
            l->ovfl_last = total;
            l->ovfl_seen = 1;
        }
    }
    if (n == 0) {
        return -ENETDOWN; /* only an adopted stream/seqpacket fd whose peer closed reads 0 */
    }
    if (n != (ssize_t)sizeof cf || (cf.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) ||
        cf.can_dlc > 8u) {
        l->stats.rx_ignored++;
        return 2;
    }
    memset(f, 0, sizeof *f);
    f->id = cf.can_id & CAN_SFF_MASK;
    f->len = cf.can_dlc;
    memcpy(f->data, cf.data, cf.can_dlc);
    if (t_ns) {
        *t_ns = ts >= 0 ? ts : real_ns();
    }
    l->stats.rx_frames++;
    return 1;
}

int hc_can_link_recv(hc_can_link *l, hc_can_frame *f, int64_t *t_ns, int timeout_ms)
{
    int64_t deadline;
    if (!l || l->fd < 0 || !f) {
        return -EINVAL;
    }
    deadline = timeout_ms > 0 ? mono_ms() + timeout_ms : 0;
    for (;;) {
        struct pollfd p = { l->fd, POLLIN, 0 };
        int wait, r = read_one(l, f, t_ns);
        if (r == 1 || r < 0) {
            return r;
        }
        if (r == 2) {
            continue;
        }
        if (timeout_ms == 0) {
            return 0;
        }
        if (timeout_ms < 0) {
            wait = -1;
        } else {
            int64_t left = deadline - mono_ms();
            if (left <= 0) {
                return 0;
            }
            wait = (int)left;
        }
        r = poll(&p, 1, wait);
        if (r < 0 && errno != EINTR) {
            return -errno;
        }
        if (r > 0 && (p.revents & (POLLERR | POLLHUP | POLLNVAL)) && !(p.revents & POLLIN)) {
            /* the pending error (ENETDOWN when the interface went down) comes with the read */
            r = read_one(l, f, t_ns);
            if (r == 1 || r < 0) {
                return r;
            }
            return (p.revents & POLLNVAL) ? -EBADF : -ENETDOWN;
        }
    }
}

void hc_can_link_close(hc_can_link *l)
{
    if (l && l->fd >= 0) {
        close(l->fd);
        l->fd = -1;
    }
}
