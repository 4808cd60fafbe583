/* hc_can_msgs.h: the bus contract between the controller (firmware), the plant (hostsim) and
 * the operator, as physical values. Bit layouts, scales, IDs and DBC live in can/proto's single
 * message table; this header is what the rest of the code programs against.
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
 */
#ifndef HC_CAN_MSGS_H
#define HC_CAN_MSGS_H

#include <stdint.h>

#define HC_PROTOCOL_VERSION 1u

typedef struct hc_can_frame {
    uint32_t id;      /* 11-bit standard identifier */
    uint8_t len;      /* 0..8 */
    uint8_t data[8];
} hc_can_frame;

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
    float q_rad[2];       /* joint angles q1, q2 */
    float f_n[2];         /* fx, fz: force applied by the end effector to the environment */
} hc_msg_sensor_a;

typedef struct hc_msg_sensor_b {
    uint8_t seq;          /* 0..15, same as the step's sensor_a */
    float qd_rad_s[2];    /* joint rates q1dot, q2dot */
} hc_msg_sensor_b;

/* controller -> plant, every step */
typedef struct hc_msg_torque {
    uint8_t seq;          /* 0..15 controller's own counter */
    uint8_t echo_seq;     /* 0..15 seq of the sensor step this answers */
    uint8_t mode;         /* hc_mode */
    uint8_t saturated;    /* 1 when a torque limit clipped the command */
    uint8_t fault;        /* 1 when a fault is latched (code in the heartbeat) */
    float tau_nm[2];      /* joint torque commands */
} hc_msg_torque;

/* operator -> controller */
typedef enum hc_mode_cmd {
    HC_CMD_DISARM = 0,
    HC_CMD_ARM = 1,
    HC_CMD_RUN = 2,
    HC_CMD_CLEAR_FAULT = 3
} hc_mode_cmd;

#endif
