/* hc_can_msgs.h: the bus contract between the controller (firmware), the plant (hostsim) and
 * the operator, as physical values. Bit layouts, scales, IDs and DBC live in can/proto's single
 * message table (hc_can_table.c, described by hc_can_table.h); this header is what the rest of
 * the code programs against.
 *
 * Conventions (see can/README.md and firmware/README.md):
 *  - Base frame: x horizontal, z vertical UP; the surface lies below the end effector.
 *  - Force f (sensor and setpoint) is the paper's f: the force the END EFFECTOR APPLIES TO THE
 *    ENVIRONMENT, in the base frame (eq 5: f = E (x - x_o) + f_o with E >= 0). Pressing down on a
 *    horizontal surface with 10 N is f_z = -10 N.
 *  - Cyclic frames carry a 4-bit sequence counter (mod 16) and a CRC-8/SAE-J1850 over ID and
 *    payload. The torque frame echoes the sequence counter of the sensor step it answers.
 *  - All functions are portable C99, no allocation. Pack returns the frame length (> 0) or
 *    -EINVAL; unpack validates everything (ID, length, CRC, ranges) before writing anything and
 *    returns 0 or a distinct negative errno (see hc_can_unpack_error_name()).
 *
 * Frame layout shared by every message (AUTOSAR E2E profile 1 style, little-endian, bit i of
 * the payload is bit (i % 8) of byte (i / 8)):
 *   byte 0        CRC-8/SAE-J1850 over [id & 0xff, id >> 8, data[1], ..., data[len-1]]
 *   bits 8..11    sequence counter, mod 16
 *   bits 12..     signals, LSB first, in the order of the message table; unused bits are 0
 *
 * Why the sensor step is two per-joint frames (and not "a" = q, f and "b" = qdot): the step
 * carries q1, q2 (20 bit each), q1dot, q2dot (16 bit) and fx, fz (16 bit) = 104 bits, and each
 * 8-byte frame has 64 - 8 (CRC) - 4 (counter) = 52 bits. q1 + q2 alone take 40 of one frame's
 * 52, so no frame can hold both angles and a force; the only exact fit at full resolution is
 * one frame per joint: {q_i, qdot_i, f_i} = 20 + 16 + 16 = 52 bits. The structs below keep the
 * application view (hc_msg_sensor_a = positions and forces, hc_msg_sensor_b = rates); the pair
 * is packed and unpacked together by hc_can_pack_sensor() / hc_can_unpack_sensor(), so a step is
 * applied whole or not at all.
 *
 * Error codes of unpack (distinct, negative errno; the same in hc_can_e2e_check()):
 *   -EINVAL   NULL argument
 *   -ENOMSG   frame ID is not the message asked for (or unknown to the table)
 *   -EMSGSIZE frame length differs from the message's DLC
 *   -EBADMSG  CRC mismatch
 *   -EPROTO   the two sensor frames of a step carry different counters
 *   -EILSEQ   a reserved (unused) bit is set
 *   -ERANGE   a signal's raw value is outside its declared [min, max]
 *   -EALREADY (E2E checker only) the counter repeats the last accepted one: a duplicate frame
 *   -EACCES   (authenticated commands) MAC mismatch
 *   -ESTALE   (authenticated commands) freshness value not newer than the last accepted one
 */
#ifndef HC_CAN_MSGS_H
#define HC_CAN_MSGS_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* 2: operator commands are authenticated (hc_can_secoc.h) and CMD_FV reports the freshness.
 * 3: SECURITY reports the command verification budget (lockouts, the latched event).
 * 4: the command MAC covers the controller's boot epoch, reported in CMD_FV (cmd_index 5).
 * 5: CMD_FV is authenticated (a 16-bit MAC); the rejection counts are its cmd_index 6. */
#define HC_PROTOCOL_VERSION 5u

typedef struct hc_can_frame {
    uint32_t id;      /* 11-bit standard identifier */
    uint8_t len;      /* 0..8 */
    uint8_t data[8];
} hc_can_frame;

/* Message IDs: explicit, never reused for another layout; the fast loop at the lowest IDs.
 * Period 0 = event-driven (operator commands). */
#define HC_CAN_ID_SENSOR_1        0x010u /* plant -> controller, 1 kHz: q1, q1dot, fx */
#define HC_CAN_ID_SENSOR_2        0x011u /* plant -> controller, 1 kHz: q2, q2dot, fz */
#define HC_CAN_ID_TORQUE          0x020u /* controller -> plant, 1 kHz: tau1, tau2, status */
#define HC_CAN_ID_CMD_MODE        0x080u /* operator -> controller: arm/disarm/run/clear */
#define HC_CAN_ID_CMD_X_D         0x081u /* operator -> controller: x_d and its ramp time */
#define HC_CAN_ID_CMD_Z_D         0x082u /* operator -> controller: z_d and its ramp time */
#define HC_CAN_ID_CMD_FX_D        0x083u /* operator -> controller: f_d x and its ramp time */
#define HC_CAN_ID_CMD_FZ_D        0x084u /* operator -> controller: f_d z and its ramp time */
#define HC_CAN_ID_HEARTBEAT       0x100u /* controller -> operator, 10 Hz */
#define HC_CAN_ID_CMD_FV          0x101u /* controller -> operator, with each heartbeat: last
                                            accepted command FV of one ID, rejections */
#define HC_CAN_ID_SECURITY        0x102u /* controller -> operator, with each heartbeat: the
                                            SECURITY event and lockouts */
#define HC_CAN_ID_TELEM_POS       0x110u /* controller -> operator, divided rate: x_e, z_e */
#define HC_CAN_ID_TELEM_FORCE     0x111u /* controller -> operator: force errors, loop time */
#define HC_CAN_ID_TELEM_COMP      0x112u /* controller -> operator: compensator output */
#define HC_CAN_ID_TELEM_COUNTERS  0x113u /* controller -> operator: rx errors, overruns, drops */

/* Frame lengths (DLC) */
#define HC_CAN_LEN_SENSOR   8u
#define HC_CAN_LEN_TORQUE   7u
#define HC_CAN_LEN_CMD      8u
#define HC_CAN_LEN_HEARTBEAT 8u
#define HC_CAN_LEN_CMD_FV 8u
#define HC_CAN_LEN_SECURITY 8u
#define HC_CAN_LEN_TELEM_POS 7u
#define HC_CAN_LEN_TELEM_FORCE 8u
#define HC_CAN_LEN_TELEM_COMP 6u
#define HC_CAN_LEN_TELEM_COUNTERS 8u

/* Nominal periods */
#define HC_CAN_HEARTBEAT_PERIOD_MS 100u
#define HC_CAN_TELEM_PERIOD_MS      20u  /* 50 Hz: every 20th step at 1 kHz */

/* Controller mode, sent in the heartbeat and the torque frame status. Never renumber. */
typedef enum hc_mode {
    HC_MODE_DISABLED = 0,
    HC_MODE_ARMED = 1,
    HC_MODE_RUNNING = 2,
    HC_MODE_FAULT = 3
} hc_mode;

/* plant -> controller, every step. The two sensor frames of one step carry the same seq. */
typedef struct hc_msg_sensor_a {
    uint8_t seq;          /* 0..15 plant step counter */
    float q_rad[2];       /* joint angles q1, q2; 20 bit, 1e-5 rad, [-5, 5] */
    float f_n[2];         /* fx, fz: force applied by the end effector to the environment;
                             16 bit, 0.01 N, [-320, 320] */
} hc_msg_sensor_a;

typedef struct hc_msg_sensor_b {
    uint8_t seq;          /* 0..15, same as the step's sensor_a */
    float qd_rad_s[2];    /* joint rates q1dot, q2dot; 16 bit, 1e-3 rad/s, [-30, 30] */
} hc_msg_sensor_b;

/* controller -> plant, every step */
typedef struct hc_msg_torque {
    uint8_t seq;          /* 0..15 controller's own counter */
    uint8_t echo_seq;     /* 0..15 seq of the sensor step this answers */
    uint8_t mode;         /* hc_mode */
    uint8_t saturated;    /* 1 when a torque limit clipped the command */
    uint8_t fault;        /* 1 when a fault is latched (code in the heartbeat) */
    float tau_nm[2];      /* joint torque commands; 16 bit, 0.005 N m, [-160, 160] */
} hc_msg_torque;

/* operator -> controller */
typedef enum hc_mode_cmd {
    HC_CMD_DISARM = 0,
    HC_CMD_ARM = 1,
    HC_CMD_RUN = 2,
    HC_CMD_CLEAR_FAULT = 3
} hc_mode_cmd;

/* Operator command frames (all 8 bytes): CRC, counter, 28 payload bits (12..39), and a 24-bit
 * MAC (bits 40..63, AES-128-CMAC truncated, AUTOSAR SecOC style). The 4-bit counter is also the
 * truncated freshness value: each command ID has its own 32-bit freshness counter whose low 4
 * bits travel as seq (see hc_can_secoc.h). Plain pack leaves the MAC bytes zero; plain unpack
 * does not look at them. */
typedef struct hc_msg_cmd_mode {
    uint8_t seq;          /* 0..15 */
    uint8_t cmd;          /* hc_mode_cmd */
} hc_msg_cmd_mode;

typedef struct hc_msg_cmd_pos {   /* HC_CAN_ID_CMD_X_D or HC_CAN_ID_CMD_Z_D */
    uint8_t seq;          /* 0..15 */
    float pos_m;          /* x_d or z_d in the base frame; 20 bit, 1e-5 m, [-5, 5] */
    float ramp_s;         /* time to ramp from the present setpoint; 8 bit, 0.1 s, [0, 25.5] */
} hc_msg_cmd_pos;

typedef struct hc_msg_cmd_force { /* HC_CAN_ID_CMD_FX_D or HC_CAN_ID_CMD_FZ_D */
    uint8_t seq;          /* 0..15 */
    float f_n;            /* f_d component (force applied by the end effector); 16 bit, 0.01 N */
    float ramp_s;         /* 8 bit, 0.1 s, [0, 25.5] */
} hc_msg_cmd_force;

/* controller -> operator */
typedef struct hc_msg_heartbeat {
    uint8_t seq;              /* 0..15 */
    uint8_t mode;             /* hc_mode */
    uint8_t fault_code;       /* latched fault code (firmware's list), 0 = none */
    uint8_t protocol_version; /* HC_PROTOCOL_VERSION of the sender */
    uint32_t uptime_ms;       /* since controller start, wraps after 49.7 days */
} hc_msg_heartbeat;

/* Freshness report (SecOC resynchronisation, hc_can_secoc.h): sent after each heartbeat, in
 * turn the boot epoch (cmd_index HC_CMD_FV_EPOCH, first after start), the rejection counts
 * (HC_CMD_FV_REJECTIONS) and each command ID (CMD_MODE, CMD_X_D, ..., CMD_FZ_D): each every 7
 * heartbeats. An operator that (re)starts signs with the reported epoch and sends last_fv + 1
 * next. Authenticated: a 16-bit MAC (bits 48..63, hc_can_secoc_sign_report) that the operator
 * checks before using a report (hc_can_secoc_verify_report). Unpack copies it into mac without
 * checking it; pack writes mac as given (0 when the caller signs afterwards). */
#define HC_CMD_FV_N_IDS 5u   /* command IDs 0x080..0x084 */
#define HC_CMD_FV_EPOCH 5u   /* cmd_index of the boot epoch report */
#define HC_CMD_FV_REJECTIONS 6u  /* cmd_index of the rejection counts */
#define HC_CMD_FV_N_REPORTS 7u
#define HC_CMD_FV_NO_EPOCH 0xFFFFFFFFu  /* epoch report: no trusted epoch, every command refused */
typedef struct hc_msg_cmd_fv {
    uint8_t seq;
    uint8_t cmd_index;    /* 0..4: the command ID HC_CAN_ID_CMD_MODE + cmd_index;
                             HC_CMD_FV_EPOCH: last_fv is the boot epoch */
    uint32_t last_fv;     /* last accepted FV of that ID (the floor, 0 by default, if none yet),
                             or the boot epoch (firmware/glue/hc_boot_epoch.h); 0 in the
                             REJECTIONS report */
    uint16_t forged;      /* REJECTIONS: commands refused as forged (-EACCES), all IDs,
                             saturating at 65535 (bits 16..31 on the wire); 0 otherwise */
    uint16_t stale;       /* REJECTIONS: commands refused as replayed/stale (-ESTALE), all
                             IDs, saturating (bits 32..47); 0 otherwise */
    uint16_t mac;         /* the report's 16-bit MAC as on the wire (bits 48..63) */
} hc_msg_cmd_fv;

/* Verification budget report (firmware/glue/hc_cmd_budget.h), after each CMD_FV. */
typedef struct hc_msg_security {
    uint8_t seq;
    uint8_t event;        /* 1: the SECURITY event is latched (a lockout happened) */
    uint8_t locked;       /* lockouts active: bit i = ID 0x080 + i, bit 5 = all IDs */
    uint8_t lockouts;     /* lockouts started, saturating at 255 */
    uint16_t forged;      /* commands refused for a wrong MAC, saturating */
    uint16_t locked_out;  /* commands dropped unverified in a lockout, saturating */
} hc_msg_security;

typedef struct hc_msg_telem_pos {
    uint8_t seq;
    float x_e_m[2];       /* position error x_e = x_d - x (eq 2), x and z; 20 bit, 1e-6 m,
                             [-0.524287, 0.524287], saturating */
} hc_msg_telem_pos;

typedef struct hc_msg_telem_force {
    uint8_t seq;
    float f_e_n[2];       /* force error f_e = f_d - f_s (eq 9), x and z; 16 bit, 0.01 N */
    uint16_t loop_time_us;/* execution time of the last control step */
} hc_msg_telem_force;

typedef struct hc_msg_telem_comp {
    uint8_t seq;
    float h_out_m_s2[2];  /* compensator output H*(f_s - f_d) of eq 4, x and z; 16 bit,
                             0.01 m/s^2, [-327.67, 327.67], saturating */
} hc_msg_telem_comp;

typedef struct hc_msg_telem_counters {
    uint8_t seq;
    uint16_t rx_errors;   /* frames dropped by the E2E checker, saturating at 65535 */
    uint16_t overruns;    /* control steps that missed their deadline, saturating */
    uint16_t tx_drops;    /* frames the link could not queue (ENOBUFS/EAGAIN), saturating */
} hc_msg_telem_counters;

/* Pack: validate the arguments (NULL, seq > 15, NaN, enum out of range -> -EINVAL), saturate
 * finite out-of-range values to the declared [min, max], write every byte of *out (id, len,
 * data; unused bits and bytes zero), and return the frame length. */
int hc_can_pack_sensor(const hc_msg_sensor_a *a, const hc_msg_sensor_b *b, hc_can_frame out[2]);
int hc_can_pack_torque(const hc_msg_torque *m, hc_can_frame *out);
int hc_can_pack_cmd_mode(const hc_msg_cmd_mode *m, hc_can_frame *out);
int hc_can_pack_cmd_pos(uint32_t id, const hc_msg_cmd_pos *m, hc_can_frame *out);
int hc_can_pack_cmd_force(uint32_t id, const hc_msg_cmd_force *m, hc_can_frame *out);
int hc_can_pack_heartbeat(const hc_msg_heartbeat *m, hc_can_frame *out);
int hc_can_pack_cmd_fv(const hc_msg_cmd_fv *m, hc_can_frame *out);
int hc_can_pack_security(const hc_msg_security *m, hc_can_frame *out);
int hc_can_pack_telem_pos(const hc_msg_telem_pos *m, hc_can_frame *out);
int hc_can_pack_telem_force(const hc_msg_telem_force *m, hc_can_frame *out);
int hc_can_pack_telem_comp(const hc_msg_telem_comp *m, hc_can_frame *out);
int hc_can_pack_telem_counters(const hc_msg_telem_counters *m, hc_can_frame *out);
/* hc_can_pack_sensor returns 2 (frames written: out[0] = SENSOR_1, out[1] = SENSOR_2) and
 * requires a->seq == b->seq. */

/* Unpack: validate, then write *out; 0 or a negative errno from the list above. The sensor
 * unpack takes both frames of one step (f1 = SENSOR_1, f2 = SENSOR_2). The cmd_pos/cmd_force
 * unpack accept either of their two IDs and return which through *id_out (may be NULL). */
int hc_can_unpack_sensor(const hc_can_frame *f1, const hc_can_frame *f2, hc_msg_sensor_a *a,
                         hc_msg_sensor_b *b);
int hc_can_unpack_torque(const hc_can_frame *f, hc_msg_torque *out);
int hc_can_unpack_cmd_mode(const hc_can_frame *f, hc_msg_cmd_mode *out);
int hc_can_unpack_cmd_pos(const hc_can_frame *f, uint32_t *id_out, hc_msg_cmd_pos *out);
int hc_can_unpack_cmd_force(const hc_can_frame *f, uint32_t *id_out, hc_msg_cmd_force *out);
int hc_can_unpack_heartbeat(const hc_can_frame *f, hc_msg_heartbeat *out);
int hc_can_unpack_cmd_fv(const hc_can_frame *f, hc_msg_cmd_fv *out);
int hc_can_unpack_security(const hc_can_frame *f, hc_msg_security *out);
int hc_can_unpack_telem_pos(const hc_can_frame *f, hc_msg_telem_pos *out);
int hc_can_unpack_telem_force(const hc_can_frame *f, hc_msg_telem_force *out);
int hc_can_unpack_telem_comp(const hc_can_frame *f, hc_msg_telem_comp *out);
int hc_can_unpack_telem_counters(const hc_can_frame *f, hc_msg_telem_counters *out);

/* Pairing the two sensor frames of a step as they arrive one by one (caller-owned state).
 * push: offer a received frame (after hc_can_e2e_check() accepted it). Returns 1 when it
 * completes a step (the other frame with the same counter is held): *a and *b are written and
 * the pair is consumed; 0 when it is held waiting for its partner (a newer frame of the same ID
 * replaces the held one); -ENOMSG when it is not a sensor frame; other unpack errors as
 * hc_can_unpack_sensor(). */
typedef struct hc_can_sensor_rx {
    hc_can_frame held[2]; /* [0] SENSOR_1, [1] SENSOR_2 */
    uint8_t have[2];
} hc_can_sensor_rx;
void hc_can_sensor_rx_init(hc_can_sensor_rx *rx);
int hc_can_sensor_rx_push(hc_can_sensor_rx *rx, const hc_can_frame *f, hc_msg_sensor_a *a,
                          hc_msg_sensor_b *b);

/* Short text for an unpack/E2E error code ("CRC mismatch", ...); "ok" for 0, "unknown error"
 * otherwise. Never NULL. */
const char *hc_can_unpack_error_name(int err);

#ifdef __cplusplus
}
#endif

#endif
