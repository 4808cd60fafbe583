/* hc_can_table.h: the single source of truth of the bus: every message and signal with its
 * bit position, width, signedness, scale, offset, range, unit, sender and receivers. The typed
 * pack/unpack (hc_can_msgs.c), the DBC writer (can/tools/candbc), candecode and the E2E checker
 * all read this table; nothing else states a bit position.
 *
 * Physical value = (raw * scale_num + offset_num) / scale_den, exactly (scales are stored as
 * ratios so the DBC prints them exactly and golden frames can be computed by hand).
 * Declared range: raw_min..raw_max (physical = same formula). Pack saturates to it, unpack
 * rejects raw values outside it with -ERANGE.
 * Bit numbering: Intel/little-endian (DBC @1); start_bit is the LSB; bit i lives in bit (i % 8)
 * of data[i / 8].
 */
#ifndef HC_CAN_TABLE_H
#define HC_CAN_TABLE_H

#include <stddef.h>
#include <stdint.h>

#include "hc_can_msgs.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Nodes (DBC BU_), as bits for receiver masks. Never renumber. */
enum hc_can_node {
    HC_NODE_PLANT = 1u << 0,
    HC_NODE_CONTROLLER = 1u << 1,
    HC_NODE_OPERATOR = 1u << 2
};
#define HC_CAN_N_NODES 3u

/* Signal roles the E2E layer needs to find. */
enum hc_can_sig_kind {
    HC_SIG_DATA = 0,
    HC_SIG_CRC = 1,      /* the CRC byte (bits 0..7) */
    HC_SIG_COUNTER = 2,  /* the 4-bit sequence counter (bits 8..11) */
    HC_SIG_MAC = 3       /* a truncated MAC: 24 bits in operator commands, 16 in CMD_FV */
};

typedef struct hc_can_value_name { /* DBC VAL_ entry */
    int64_t raw;
    const char *name;
} hc_can_value_name;

typedef struct hc_can_signal {
    const char *name;       /* DBC signal name, [A-Za-z_][A-Za-z0-9_]* */
    uint8_t start_bit;      /* LSB position, 0..63 */
    uint8_t bit_len;        /* 1..32 */
    uint8_t is_signed;      /* two's complement when 1 (DBC @1-) */
    uint8_t kind;           /* enum hc_can_sig_kind */
    int32_t scale_num;      /* physical = (raw * scale_num + offset_num) / scale_den */
    int32_t scale_den;      /* > 0 */
    int32_t offset_num;
    int64_t raw_min;        /* declared range, raw units */
    int64_t raw_max;
    const char *unit;       /* "" when dimensionless */
    const char *comment;    /* DBC CM_ SG_ */
    const hc_can_value_name *values; /* DBC VAL_ table or NULL */
    uint8_t n_values;
} hc_can_signal;

typedef struct hc_can_message {
    uint32_t id;            /* 11-bit */
    const char *name;       /* DBC message name */
    uint8_t dlc;
    uint8_t sender;         /* one enum hc_can_node bit */
    uint8_t receivers;      /* enum hc_can_node bits */
    uint16_t period_ms;     /* nominal cycle; 0 = event (operator commands) */
    const char *comment;    /* DBC CM_ BO_ */
    const hc_can_signal *signals;
    uint8_t n_signals;
} hc_can_message;

#define HC_CAN_N_MESSAGES 15u

/* Scales (scale_den, with scale_num = 1 and offset 0) and symmetric raw limits of the fast-loop
 * signals. The table entries of SENSOR_1/2 and TORQUE are written with these macros, and the
 * specialised pack/unpack of those messages (hc_can_msgs.c) uses the same macros, so the numbers
 * are stated once; their bit positions are checked against the table by tests/can/test_fast.c. */
#define HC_CAN_Q_DEN    100000  /* q1, q2: 1e-5 rad */
#define HC_CAN_Q_LIM    500000  /* +-5 rad */
#define HC_CAN_QD_DEN   1000    /* q1dot, q2dot: 1e-3 rad/s */
#define HC_CAN_QD_LIM   30000   /* +-30 rad/s */
#define HC_CAN_F_DEN    100     /* fx, fz: 0.01 N */
#define HC_CAN_F_LIM    32000   /* +-320 N */
#define HC_CAN_TAU_DEN  200     /* tau1, tau2: 0.005 N m */
#define HC_CAN_TAU_LIM  32000   /* +-160 N m */

/* The table, sorted by ID. hc_can_message_at(i) for i < HC_CAN_N_MESSAGES, NULL beyond. */
const hc_can_message *hc_can_message_at(size_t i);
/* Message by ID, or NULL when the ID is not ours. *index_out (may be NULL) gets its index. */
const hc_can_message *hc_can_find(uint32_t id, size_t *index_out);
/* Node name for one enum hc_can_node bit ("PLANT", "CONTROLLER", "OPERATOR"), NULL otherwise. */
const char *hc_can_node_name(unsigned node_bit);

/* Raw bit access, byte by byte with shifts and masks (no host-endian memcpy).
 * get: sign-extended when the signal is signed. put: writes the low bit_len bits of raw. */
int64_t hc_can_signal_get_raw(const hc_can_signal *s, const uint8_t data[8]);
void hc_can_signal_put_raw(const hc_can_signal *s, uint8_t data[8], int64_t raw);
/* Physical <-> raw in float (the firmware's arithmetic). to_raw rounds to nearest and saturates
 * to [raw_min, raw_max]; NaN is the caller's to reject. */
int64_t hc_can_signal_to_raw(const hc_can_signal *s, float phys);
float hc_can_signal_to_phys(const hc_can_signal *s, int64_t raw);
/* Signal by name within a message, or NULL. */
const hc_can_signal *hc_can_signal_find(const hc_can_message *m, const char *name);
/* Bit mask of the payload bits some signal of m occupies (bit i = payload bit i). */
uint64_t hc_can_used_bits(const hc_can_message *m);

/* Validate a frame against the table entry of its ID: ID known (-ENOMSG), length (-EMSGSIZE),
 * CRC (-EBADMSG), reserved bits zero (-EILSEQ), every data signal in range (-ERANGE).
 * Returns 0 and sets *msg_out (may be NULL) on success. Counter continuity is the E2E
 * checker's job (hc_can_e2e.h). */
int hc_can_validate(const hc_can_frame *frame, const hc_can_message **msg_out);
/* The same, walking the table for every ID (hc_can_validate() takes the specialised checks of
 * hc_can_validate_fast() for SENSOR_1/2 and TORQUE); the reference it is tested against. */
int hc_can_validate_table(const hc_can_frame *frame, const hc_can_message **msg_out);
/* Specialised validation of a non-NULL frame with a fast-loop ID (SENSOR_1/2, TORQUE): 0 or the
 * error hc_can_validate_table() gives; 1 when the ID is not one of those three. */
int hc_can_validate_fast(const hc_can_frame *frame);

/* The table-driven (generic) pack/unpack of the fast-loop messages: same contract as
 * hc_can_pack_sensor() etc. in hc_can_msgs.h, computed by walking the table signal by signal
 * (64-bit raw helpers, hc_can_validate). The public functions are specialised, hand-unrolled
 * versions; these stay as the reference they are tested against (tests/can/test_fast.c) and
 * are dropped from the firmware image by --gc-sections. */
int hc_can_pack_sensor_table(const hc_msg_sensor_a *a, const hc_msg_sensor_b *b,
                             hc_can_frame out[2]);
int hc_can_unpack_sensor_table(const hc_can_frame *f1, const hc_can_frame *f2,
                               hc_msg_sensor_a *a, hc_msg_sensor_b *b);
int hc_can_pack_torque_table(const hc_msg_torque *m, hc_can_frame *out);
int hc_can_unpack_torque_table(const hc_can_frame *f, hc_msg_torque *out);

#ifdef __cplusplus
}
#endif

#endif
