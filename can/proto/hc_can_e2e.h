/* hc_can_e2e.h: end-to-end protection (AUTOSAR E2E profile 1 style): CRC-8/SAE-J1850 over the
 * frame ID and payload, and the receive-side checker that counts, per message ID, good frames,
 * CRC failures, wrong lengths, counter gaps (lost frames), repeats, plus unknown IDs.
 * Portable C99, caller-owned state, no allocation.
 */
#ifndef HC_CAN_E2E_H
#define HC_CAN_E2E_H

#include <stddef.h>
#include <stdint.h>

#include "hc_can_msgs.h"
#include "hc_can_table.h"

#ifdef __cplusplus
extern "C" {
#endif

/* CRC-8/SAE-J1850: poly 0x1D, init 0xFF, no reflection, xorout 0xFF.
 * Worked example (catalogue check value): hc_can_crc8("123456789", 9) == 0x4B. */
uint8_t hc_can_crc8(const uint8_t *bytes, size_t n);

/* The byte-wise table of the same CRC: hc_can_crc8_table[b] is the register after shifting the
 * byte b through the polynomial eight times (no init, no xorout), so one step is
 * crc = hc_can_crc8_table[crc ^ byte]. 256 bytes of flash (.rodata). The entries are computed
 * by the compiler from the polynomial, not typed in: the table is linear over GF(2)
 * (T[a ^ b] = T[a] ^ T[b]), so T[i] is the XOR of T[1 << k] over the bits k set in i, and
 * T[1 << (k + 1)] = x * T[1 << k] mod the polynomial (HC_CRC8_XTIME). tests/can/test_proto.c
 * checks all 256 against a bitwise reference. */
#define HC_CRC8_POLY 0x1Du
#define HC_CRC8_XTIME(v) ((((unsigned)(v) << 1) ^ (((unsigned)(v) & 0x80u) ? HC_CRC8_POLY : 0u)) & 0xFFu)
enum hc_crc8_basis {
    HC_CRC8_T01 = HC_CRC8_POLY,
    HC_CRC8_T02 = HC_CRC8_XTIME(HC_CRC8_T01),
    HC_CRC8_T04 = HC_CRC8_XTIME(HC_CRC8_T02),
    HC_CRC8_T08 = HC_CRC8_XTIME(HC_CRC8_T04),
    HC_CRC8_T10 = HC_CRC8_XTIME(HC_CRC8_T08),
    HC_CRC8_T20 = HC_CRC8_XTIME(HC_CRC8_T10),
    HC_CRC8_T40 = HC_CRC8_XTIME(HC_CRC8_T20),
    HC_CRC8_T80 = HC_CRC8_XTIME(HC_CRC8_T40)
};
/* T[i] as an integer constant expression (i in 0..255). */
#define HC_CRC8_ENTRY(i)                                                                     \
    ((((i) & 0x01u) ? (unsigned)HC_CRC8_T01 : 0u) ^ (((i) & 0x02u) ? (unsigned)HC_CRC8_T02 : 0u) ^ \
     (((i) & 0x04u) ? (unsigned)HC_CRC8_T04 : 0u) ^ (((i) & 0x08u) ? (unsigned)HC_CRC8_T08 : 0u) ^ \
     (((i) & 0x10u) ? (unsigned)HC_CRC8_T10 : 0u) ^ (((i) & 0x20u) ? (unsigned)HC_CRC8_T20 : 0u) ^ \
     (((i) & 0x40u) ? (unsigned)HC_CRC8_T40 : 0u) ^ (((i) & 0x80u) ? (unsigned)HC_CRC8_T80 : 0u))
/* The register after the two ID bytes of a frame (init 0xFF), a constant for a fixed ID. */
#define HC_CRC8_AFTER_ID(id) HC_CRC8_ENTRY(HC_CRC8_ENTRY(0xFFu ^ ((id) & 0xFFu)) ^ (((id) >> 8) & 0xFFu))
extern const uint8_t hc_can_crc8_table[256];
/* The frame CRC: CRC-8/SAE-J1850 over [id & 0xff, (id >> 8) & 0xff, data[1], ..., data[len-1]]
 * (byte 0 holds the CRC itself). */
uint8_t hc_can_frame_crc(const hc_can_frame *f);

/* Per-message receive counters. */
typedef struct hc_can_e2e_counts {
    uint32_t ok;           /* accepted frames */
    uint32_t crc_errors;   /* -EBADMSG */
    uint32_t len_errors;   /* -EMSGSIZE */
    uint32_t reserved_errors; /* -EILSEQ */
    uint32_t range_errors; /* -ERANGE */
    uint32_t repeats;      /* -EALREADY: same counter as the last accepted frame */
    uint32_t gaps;         /* accepted frames that followed at least one lost frame */
    uint32_t lost;         /* sum of gap sizes: frames missing between accepted ones */
} hc_can_e2e_counts;

typedef struct hc_can_e2e_rx {
    hc_can_e2e_counts msg[HC_CAN_N_MESSAGES]; /* indexed like hc_can_message_at() */
    uint8_t last_seq[HC_CAN_N_MESSAGES];
    uint8_t have_last[HC_CAN_N_MESSAGES];
    uint32_t unknown_id;   /* -ENOMSG: frames whose ID is not in the table */
} hc_can_e2e_rx;

void hc_can_e2e_init(hc_can_e2e_rx *rx);
/* Check one received frame (hc_can_validate(), then the counter against the last accepted one
 * of the same ID) and count the outcome. Returns the number of frames lost just before this one
 * (>= 0; the frame is accepted) or a negative errno (the frame is counted and must be dropped).
 * A gap of d = (seq - last - 1) mod 16 counts as d lost frames; d = 15 is a repeat (seq == last).
 * The first frame of an ID after init is accepted with 0 lost. */
int hc_can_e2e_check(hc_can_e2e_rx *rx, const hc_can_frame *f);
/* The same checks and counts without the counter rule (no repeat, gap or lost counting, the
 * last counter untouched): for authenticated frames (operator commands), whose 4-bit counter is
 * the truncated SecOC freshness value that hc_can_secoc_verify() checks; a repeat there is a
 * replay, refused as -ESTALE, and an unauthenticated frame must not move the receiver's counter
 * state. 0 (accepted) or the errno of hc_can_e2e_check(). */
int hc_can_e2e_check_data(hc_can_e2e_rx *rx, const hc_can_frame *f);
/* Counters of one ID, or NULL when the ID is not in the table. */
const hc_can_e2e_counts *hc_can_e2e_counts_of(const hc_can_e2e_rx *rx, uint32_t id);
/* Frames dropped by the checker: unknown IDs plus every per-ID error counter (not ok, gaps or
 * lost), for telemetry's rx_errors. */
uint32_t hc_can_e2e_total_errors(const hc_can_e2e_rx *rx);

#ifdef __cplusplus
}
#endif

#endif
