/* hc_port.h: the few services a platform gives the portable glue (firmware/glue/hc_app): send a
 * CAN frame, read a monotonic clock, stop on an unrecoverable error. A platform fills one const
 * hc_port at start (moteus style: a struct of hooks, no #ifdefs in the control code). Receiving
 * is not a hook: the platform pushes frames into hc_app_rx() from its own loop or RX ring, and
 * calls hc_app_step() at the step (per sensor step in lockstep, per timer tick in realtime).
 *
 * Contract:
 *  - can_send: never blocks; >= 0 when queued, -errno when not (-EAGAIN/-ENOBUFS: queue full,
 *    -ENETDOWN: interface down or bus-off). The frame is dropped on failure; the glue counts it.
 *  - time_us: monotonic microseconds since start (only differences and the heartbeat's uptime
 *    use it; the control law never reads a clock: in lockstep time is the step count).
 *  - panic: an unrecoverable platform error (never called by the glue for bus or sensor
 *    problems, which are faults with a safe output). Must not return.
 */
#ifndef HC_PORT_H
#define HC_PORT_H

#include <stdint.h>

#include "hc_can_msgs.h"

typedef struct hc_port {
    void *ctx;                                           /* passed back to every hook */
    int (*can_send)(void *ctx, const hc_can_frame *f);
    uint64_t (*time_us)(void *ctx);
    void (*panic)(void *ctx, const char *why);
} hc_port;

#endif
