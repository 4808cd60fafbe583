/* hc_bridge.h: CAN frames -> the HC_CONTROLLER and HC_BUS telemetry messages. The one decoder
 * of the firmware's frames for telemetry, used by can2lcm (a real board, or a candump log) and
 * available to hostsim (feed it every frame it sends and receives), so hardware and simulation
 * are monitored by the same code.
 *
 * No I/O and no allocation: the caller feeds frames with their bus time stamps and publishes
 * what the bridge says is due. Frames are checked with can/proto's E2E checker (CRC, length,
 * range, counter); a bad frame is counted and never decoded.
 *
 * HC_CONTROLLER: one message per accepted torque frame (the control rate), carrying that
 * frame and the last accepted heartbeat and telemetry frames (*_frames count them).
 * HC_BUS: one message each bus_period_us of frame time (first at the first frame), over the
 * last window_us of frames: frames per second per ID, bus load from the exact length of each
 * frame on the wire (stuff bits included), and totals since start: frames, lost (counter gaps),
 * CRC errors per ID; bad frames (length, reserved bits, range, repeats, unknown ID); late torque
 * frames (echo_seq not the newest sensor step's counter: the answer came after the plant's next
 * step); rx_overflow as the caller reports it (hc_bridge_set_rx_overflow).
 */
#ifndef HC_BRIDGE_H
#define HC_BRIDGE_H

#include <stdint.h>

#include "hc_can_e2e.h"
#include "hc_can_msgs.h"
#include "hinfcontact_bus_t.h"
#include "hinfcontact_controller_t.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HC_BRIDGE_RING 8192 /* frames remembered for the window: >= window x frame rate */

typedef struct hc_bridge_config {
    int64_t bus_period_us; /* HC_BUS period in frame time, > 0 (1000: the 1 kHz control rate) */
    int64_t window_us;     /* rates and load window, > 0 (e.g. 100000) */
    int32_t bitrate_bps;   /* nominal bit rate, > 0 (1000000) */
} hc_bridge_config;

/* The configuration can2lcm uses by default and hostsim always uses, so that both publish the
 * same HC_BUS messages from the same frames: 1 ms periods, a 100 ms window, 1 Mbit/s. */
#define HC_BRIDGE_DEFAULT_BUS_PERIOD_US 1000
#define HC_BRIDGE_DEFAULT_WINDOW_US 100000
#define HC_BRIDGE_DEFAULT_BITRATE_BPS 1000000

typedef struct hc_bridge_id_stats {
    uint32_t id;
    int64_t frames;        /* every frame seen with this ID, good or bad */
} hc_bridge_id_stats;

typedef struct hc_bridge {
    hc_bridge_config cfg;
    hc_can_e2e_rx e2e;
    hinfcontact_controller_t ctl;
    hc_bridge_id_stats ids[16];
    int n_ids;
    int64_t id_overflow;   /* frames of IDs beyond the 16 slots (still in the load) */
    int64_t late;
    int64_t rx_overflow;
    int have_sensor;
    uint8_t sensor_seq;    /* counter of the newest accepted SENSOR_1 frame */
    int64_t t_first_us, next_bus_us;
    struct { int64_t t_us; uint32_t id; uint16_t bits; } ring[HC_BRIDGE_RING];
    int ring_head, ring_len;
    int64_t ring_dropped;  /* frames pushed out of the ring before leaving the window */
} hc_bridge;

/* 0, or -EINVAL for a bad configuration. */
int hc_bridge_init(hc_bridge *b, const hc_bridge_config *cfg);

/* What hc_bridge_feed() made due (bits). */
enum { HC_BRIDGE_CONTROLLER = 1, HC_BRIDGE_BUS = 2 };

/* Feed one frame received (or sent) at t_us (microseconds since the epoch; non-decreasing).
 * Returns the bits of what is due: with HC_BRIDGE_CONTROLLER, *ctl_out (may be NULL) is the new
 * controller message; with HC_BRIDGE_BUS, *bus_out (may be NULL) is the bus message for the
 * period that ended (stamped at its end). utime is set; seq is left to the publisher. */
int hc_bridge_feed(hc_bridge *b, int64_t t_us, const hc_can_frame *f,
                   hinfcontact_controller_t *ctl_out, hinfcontact_bus_t *bus_out);

/* The bus message as of t_us (e.g. at the end of a log). */
void hc_bridge_bus(hc_bridge *b, int64_t t_us, hinfcontact_bus_t *out);

/* Frames the kernel dropped before the caller could read them (SO_RXQ_OVFL total). */
void hc_bridge_set_rx_overflow(hc_bridge *b, int64_t total);

/* Exact number of bits a classic CAN 2.0A data frame (11-bit ID, len 0..8) occupies on the
 * wire: SOF, arbitration, control, data, CRC-15 with bit stuffing over SOF..CRC, then CRC
 * delimiter, ACK slot and delimiter, 7-bit EOF and the 3-bit intermission. 47 + 8 len bits
 * without stuff bits; at most 135 for 8 bytes. -EINVAL for id > 0x7ff or len > 8. */
int hc_bridge_frame_bits(const hc_can_frame *f);

/* CRC-15/CAN (poly 0x4599, init 0) over nbits bits, MSB first from bytes. */
uint16_t hc_bridge_crc15(const uint8_t *bytes, int nbits);

#ifdef __cplusplus
}
#endif

#endif
