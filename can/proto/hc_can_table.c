/* hc_can_table.c: the message table, the single source of truth of the bus (see
 * hc_can_table.h). To add a message: give it a new ID (never reuse one), append its signals
 * after the CRC and counter, add it here in ID order, bump HC_CAN_N_MESSAGES, add typed
 * pack/unpack in hc_can_msgs.c and golden frames in tests/can/test_proto.c. Changing a layout
 * means a new ID and a new HC_PROTOCOL_VERSION.
 */
#include "hc_can_table.h"

#include <math.h>
#include <string.h>

#define ARRAY_LEN(a) (sizeof(a) / sizeof((a)[0]))

/* Common head of every frame: CRC byte 0, counter bits 8..11. */
#define SIG_CRC                                                                              \
    { "crc", 0, 8, 0, HC_SIG_CRC, 1, 1, 0, 0, 255, "",                                       \
      "CRC-8/SAE-J1850 (poly 0x1D, init 0xFF, xorout 0xFF) over ID (2 bytes LE) and bytes 1..", \
      NULL, 0 }
#define SIG_SEQ                                                                              \
    { "seq", 8, 4, 0, HC_SIG_COUNTER, 1, 1, 0, 0, 15, "",                                    \
      "Sequence counter mod 16 (E2E); commands: low 4 bits of the freshness value", NULL, 0 }
#define SIG_MAC                                                                              \
    { "mac", 40, 24, 0, HC_SIG_MAC, 1, 1, 0, 0, 0xFFFFFF, "",                                \
      "AES-128-CMAC truncated to 24 bits (SecOC style); 0 when unauthenticated", NULL, 0 }
/* (CMD_FV carries its own 16-bit MAC, sig_cmd_fv) */

static const hc_can_value_name mode_values[] = {
    { 0, "DISABLED" }, { 1, "ARMED" }, { 2, "RUNNING" }, { 3, "FAULT" }
};
static const hc_can_value_name cmd_values[] = {
    { 0, "DISARM" }, { 1, "ARM" }, { 2, "RUN" }, { 3, "CLEAR_FAULT" }
};
static const hc_can_value_name bool_values[] = { { 0, "NO" }, { 1, "YES" } };

/* Sensor frames: one per joint, {q_i, qdot_i, f_i} = 20 + 16 + 16 bits (see hc_can_msgs.h). */
static const hc_can_signal sig_sensor_1[] = {
    SIG_CRC, SIG_SEQ,
    { "q1", 12, 20, 1, HC_SIG_DATA, 1, HC_CAN_Q_DEN, 0, -HC_CAN_Q_LIM, HC_CAN_Q_LIM, "rad",
      "Joint 1 angle", NULL, 0 },
    { "q1dot", 32, 16, 1, HC_SIG_DATA, 1, HC_CAN_QD_DEN, 0, -HC_CAN_QD_LIM, HC_CAN_QD_LIM, "rad/s",
      "Joint 1 rate", NULL, 0 },
    { "fx", 48, 16, 1, HC_SIG_DATA, 1, HC_CAN_F_DEN, 0, -HC_CAN_F_LIM, HC_CAN_F_LIM, "N",
      "Force applied by the end effector to the environment, x (eq 5)", NULL, 0 },
};
static const hc_can_signal sig_sensor_2[] = {
    SIG_CRC, SIG_SEQ,
    { "q2", 12, 20, 1, HC_SIG_DATA, 1, HC_CAN_Q_DEN, 0, -HC_CAN_Q_LIM, HC_CAN_Q_LIM, "rad",
      "Joint 2 angle (relative to link 1)", NULL, 0 },
    { "q2dot", 32, 16, 1, HC_SIG_DATA, 1, HC_CAN_QD_DEN, 0, -HC_CAN_QD_LIM, HC_CAN_QD_LIM, "rad/s",
      "Joint 2 rate", NULL, 0 },
    { "fz", 48, 16, 1, HC_SIG_DATA, 1, HC_CAN_F_DEN, 0, -HC_CAN_F_LIM, HC_CAN_F_LIM, "N",
      "Force applied by the end effector to the environment, z up (pressing down < 0)", NULL,
      0 },
};
static const hc_can_signal sig_torque[] = {
    SIG_CRC, SIG_SEQ,
    { "echo_seq", 12, 4, 0, HC_SIG_DATA, 1, 1, 0, 0, 15, "",
      "seq of the sensor step this torque answers", NULL, 0 },
    { "tau1", 16, 16, 1, HC_SIG_DATA, 1, HC_CAN_TAU_DEN, 0, -HC_CAN_TAU_LIM, HC_CAN_TAU_LIM, "N.m",
      "Joint 1 torque command (eq 3)", NULL, 0 },
    { "tau2", 32, 16, 1, HC_SIG_DATA, 1, HC_CAN_TAU_DEN, 0, -HC_CAN_TAU_LIM, HC_CAN_TAU_LIM, "N.m",
      "Joint 2 torque command (eq 3)", NULL, 0 },
    { "mode", 48, 4, 0, HC_SIG_DATA, 1, 1, 0, 0, 3, "", "Controller mode", mode_values, 4 },
    { "saturated", 52, 1, 0, HC_SIG_DATA, 1, 1, 0, 0, 1, "",
      "A torque limit clipped the command", bool_values, 2 },
    { "fault", 53, 1, 0, HC_SIG_DATA, 1, 1, 0, 0, 1, "",
      "A fault is latched (code in HEARTBEAT)", bool_values, 2 },
};
static const hc_can_signal sig_cmd_mode[] = {
    SIG_CRC, SIG_SEQ,
    { "cmd", 12, 4, 0, HC_SIG_DATA, 1, 1, 0, 0, 3, "", "Mode command", cmd_values, 4 },
    SIG_MAC,
};
static const hc_can_signal sig_cmd_x_d[] = {
    SIG_CRC, SIG_SEQ,
    { "x_d", 12, 20, 1, HC_SIG_DATA, 1, 100000, 0, -500000, 500000, "m",
      "Desired end-effector x (eq 2)", NULL, 0 },
    { "ramp", 32, 8, 0, HC_SIG_DATA, 1, 10, 0, 0, 255, "s",
      "Time to ramp from the present setpoint", NULL, 0 },
    SIG_MAC,
};
static const hc_can_signal sig_cmd_z_d[] = {
    SIG_CRC, SIG_SEQ,
    { "z_d", 12, 20, 1, HC_SIG_DATA, 1, 100000, 0, -500000, 500000, "m",
      "Desired end-effector z, up (eq 2)", NULL, 0 },
    { "ramp", 32, 8, 0, HC_SIG_DATA, 1, 10, 0, 0, 255, "s",
      "Time to ramp from the present setpoint", NULL, 0 },
    SIG_MAC,
};
static const hc_can_signal sig_cmd_fx_d[] = {
    SIG_CRC, SIG_SEQ,
    { "fx_d", 12, 16, 1, HC_SIG_DATA, 1, 100, 0, -32000, 32000, "N",
      "Desired force x (applied by the end effector, eq 2)", NULL, 0 },
    { "ramp", 32, 8, 0, HC_SIG_DATA, 1, 10, 0, 0, 255, "s",
      "Time to ramp from the present setpoint", NULL, 0 },
    SIG_MAC,
};
static const hc_can_signal sig_cmd_fz_d[] = {
    SIG_CRC, SIG_SEQ,
    { "fz_d", 12, 16, 1, HC_SIG_DATA, 1, 100, 0, -32000, 32000, "N",
      "Desired force z (applied by the end effector; pressing down < 0)", NULL, 0 },
    { "ramp", 32, 8, 0, HC_SIG_DATA, 1, 10, 0, 0, 255, "s",
      "Time to ramp from the present setpoint", NULL, 0 },
    SIG_MAC,
};
static const hc_can_signal sig_heartbeat[] = {
    SIG_CRC, SIG_SEQ,
    { "mode", 12, 4, 0, HC_SIG_DATA, 1, 1, 0, 0, 3, "", "Controller mode", mode_values, 4 },
    { "fault_code", 16, 8, 0, HC_SIG_DATA, 1, 1, 0, 0, 255, "",
      "Latched fault code, 0 = none (firmware's list)", NULL, 0 },
    { "protocol_version", 24, 8, 0, HC_SIG_DATA, 1, 1, 0, 0, 255, "",
      "HC_PROTOCOL_VERSION of the controller", NULL, 0 },
    { "uptime", 32, 32, 0, HC_SIG_DATA, 1, 1, 0, 0, 0xFFFFFFFFll, "ms",
      "Time since controller start", NULL, 0 },
};
static const hc_can_value_name cmd_index_values[] = {
    { 0, "CMD_MODE" }, { 1, "CMD_X_D" }, { 2, "CMD_Z_D" }, { 3, "CMD_FX_D" }, { 4, "CMD_FZ_D" },
    { 5, "BOOT_EPOCH" }, { 6, "REJECTIONS" }
};
static const hc_can_signal sig_cmd_fv[] = {
    SIG_CRC, SIG_SEQ,
    { "cmd_index", 12, 4, 0, HC_SIG_DATA, 1, 1, 0, 0, 6, "",
      "Command ID reported: 0x080 + cmd_index; 5: last_fv is the controller's boot epoch; "
      "6: last_fv is the rejection counts", cmd_index_values, 7 },
    { "last_fv", 16, 32, 0, HC_SIG_DATA, 1, 1, 0, 0, 0xFFFFFFFFll, "",
      "Last accepted freshness value of that command ID; the operator sends last_fv + 1. "
      "BOOT_EPOCH: the epoch every command MAC of this boot covers (0xFFFFFFFF: none, every "
      "command is refused). REJECTIONS: commands refused as forged (bits 0..15) and as "
      "replayed or stale (bits 16..31), all IDs, saturating", NULL, 0 },
    { "mac", 48, 16, 0, HC_SIG_MAC, 1, 1, 0, 0, 0xFFFF, "",
      "AES-128-CMAC with the command key over ID and bytes 1..5, truncated to 16 bits", NULL,
      0 },
};
static const hc_can_signal sig_security[] = {
    SIG_CRC, SIG_SEQ,
    { "event", 12, 1, 0, HC_SIG_DATA, 1, 1, 0, 0, 1, "",
      "SECURITY event latched: a command verification lockout happened (cleared by an "
      "authenticated CLEAR_FAULT)", bool_values, 2 },
    { "locked", 13, 6, 0, HC_SIG_DATA, 1, 1, 0, 0, 63, "",
      "Lockouts active now: bit i = command ID 0x080 + i, bit 5 = all command IDs", NULL, 0 },
    { "lockouts", 24, 8, 0, HC_SIG_DATA, 1, 1, 0, 0, 255, "",
      "Lockouts started since controller start, saturating", NULL, 0 },
    { "forged", 32, 16, 0, HC_SIG_DATA, 1, 1, 0, 0, 65535, "",
      "Commands refused for a wrong MAC (all IDs), saturating", NULL, 0 },
    { "locked_out", 48, 16, 0, HC_SIG_DATA, 1, 1, 0, 0, 65535, "",
      "Commands dropped unverified during a lockout (all IDs), saturating", NULL, 0 },
};
static const hc_can_signal sig_telem_pos[] = {
    SIG_CRC, SIG_SEQ,
    { "x_e", 12, 20, 1, HC_SIG_DATA, 1, 1000000, 0, -524287, 524287, "m",
      "Position error x_d - x (eq 2), saturating", NULL, 0 },
    { "z_e", 32, 20, 1, HC_SIG_DATA, 1, 1000000, 0, -524287, 524287, "m",
      "Position error z_d - z (eq 2), saturating", NULL, 0 },
};
static const hc_can_signal sig_telem_force[] = {
    SIG_CRC, SIG_SEQ,
    { "fe_x", 12, 16, 1, HC_SIG_DATA, 1, 100, 0, -32767, 32767, "N",
      "Force error f_d - f_s, x (eq 9), saturating", NULL, 0 },
    { "fe_z", 28, 16, 1, HC_SIG_DATA, 1, 100, 0, -32767, 32767, "N",
      "Force error f_d - f_s, z (eq 9), saturating", NULL, 0 },
    { "loop_time", 44, 16, 0, HC_SIG_DATA, 1, 1, 0, 0, 65535, "us",
      "Execution time of the last control step", NULL, 0 },
};
static const hc_can_signal sig_telem_comp[] = {
    SIG_CRC, SIG_SEQ,
    { "h_x", 12, 16, 1, HC_SIG_DATA, 1, 100, 0, -32767, 32767, "m/s^2",
      "Compensator output H*(f_s - f_d), x (eq 4), saturating", NULL, 0 },
    { "h_z", 28, 16, 1, HC_SIG_DATA, 1, 100, 0, -32767, 32767, "m/s^2",
      "Compensator output H*(f_s - f_d), z (eq 4), saturating", NULL, 0 },
};
static const hc_can_signal sig_telem_counters[] = {
    SIG_CRC, SIG_SEQ,
    { "rx_errors", 12, 16, 0, HC_SIG_DATA, 1, 1, 0, 0, 65535, "",
      "Frames dropped by the E2E checker, saturating", NULL, 0 },
    { "overruns", 28, 16, 0, HC_SIG_DATA, 1, 1, 0, 0, 65535, "",
      "Control steps that missed their deadline, saturating", NULL, 0 },
    { "tx_drops", 44, 16, 0, HC_SIG_DATA, 1, 1, 0, 0, 65535, "",
      "Frames the link could not queue, saturating", NULL, 0 },
};

#define P HC_NODE_PLANT
#define C HC_NODE_CONTROLLER
#define O HC_NODE_OPERATOR
#define MSG(id, name, dlc, snd, rcv, per, cm, sigs) \
    { id, name, dlc, snd, rcv, per, cm, sigs, (uint8_t)ARRAY_LEN(sigs) }

static const hc_can_message table[HC_CAN_N_MESSAGES] = {
    MSG(HC_CAN_ID_SENSOR_1, "SENSOR_1", HC_CAN_LEN_SENSOR, P, C, 1,
        "Plant step k, joint 1 and fx; same seq as SENSOR_2 of the step", sig_sensor_1),
    MSG(HC_CAN_ID_SENSOR_2, "SENSOR_2", HC_CAN_LEN_SENSOR, P, C, 1,
        "Plant step k, joint 2 and fz; same seq as SENSOR_1 of the step", sig_sensor_2),
    MSG(HC_CAN_ID_TORQUE, "TORQUE", HC_CAN_LEN_TORQUE, C, P | O, 1,
        "Joint torque commands answering sensor step echo_seq", sig_torque),
    MSG(HC_CAN_ID_CMD_MODE, "CMD_MODE", HC_CAN_LEN_CMD, O, C, 0,
        "Operator mode command (arm, disarm, run, clear fault)", sig_cmd_mode),
    MSG(HC_CAN_ID_CMD_X_D, "CMD_X_D", HC_CAN_LEN_CMD, O, C, 0,
        "Operator setpoint x_d with ramp time", sig_cmd_x_d),
    MSG(HC_CAN_ID_CMD_Z_D, "CMD_Z_D", HC_CAN_LEN_CMD, O, C, 0,
        "Operator setpoint z_d with ramp time", sig_cmd_z_d),
    MSG(HC_CAN_ID_CMD_FX_D, "CMD_FX_D", HC_CAN_LEN_CMD, O, C, 0,
        "Operator force setpoint f_d x with ramp time", sig_cmd_fx_d),
    MSG(HC_CAN_ID_CMD_FZ_D, "CMD_FZ_D", HC_CAN_LEN_CMD, O, C, 0,
        "Operator force setpoint f_d z with ramp time", sig_cmd_fz_d),
    MSG(HC_CAN_ID_HEARTBEAT, "HEARTBEAT", HC_CAN_LEN_HEARTBEAT, C, O | P,
        HC_CAN_HEARTBEAT_PERIOD_MS, "Controller heartbeat", sig_heartbeat),
    MSG(HC_CAN_ID_CMD_FV, "CMD_FV", HC_CAN_LEN_CMD_FV, C, O, HC_CAN_HEARTBEAT_PERIOD_MS,
        "Command freshness (SecOC resync): last accepted FV of one command ID, rejections",
        sig_cmd_fv),
    MSG(HC_CAN_ID_SECURITY, "SECURITY", HC_CAN_LEN_SECURITY, C, O, HC_CAN_HEARTBEAT_PERIOD_MS,
        "Command verification budget (hc_cmd_budget.h): the SECURITY event, lockouts", sig_security),
    MSG(HC_CAN_ID_TELEM_POS, "TELEM_POS", HC_CAN_LEN_TELEM_POS, C, O, HC_CAN_TELEM_PERIOD_MS,
        "Telemetry: position errors", sig_telem_pos),
    MSG(HC_CAN_ID_TELEM_FORCE, "TELEM_FORCE", HC_CAN_LEN_TELEM_FORCE, C, O,
        HC_CAN_TELEM_PERIOD_MS, "Telemetry: force errors and loop time", sig_telem_force),
    MSG(HC_CAN_ID_TELEM_COMP, "TELEM_COMP", HC_CAN_LEN_TELEM_COMP, C, O,
        HC_CAN_TELEM_PERIOD_MS, "Telemetry: force compensator output", sig_telem_comp),
    MSG(HC_CAN_ID_TELEM_COUNTERS, "TELEM_COUNTERS", HC_CAN_LEN_TELEM_COUNTERS, C, O,
        HC_CAN_TELEM_PERIOD_MS, "Telemetry: error and overrun counters", sig_telem_counters),
};

const hc_can_message *hc_can_message_at(size_t i)
{
    return i < HC_CAN_N_MESSAGES ? &table[i] : NULL;
}

const hc_can_message *hc_can_find(uint32_t id, size_t *index_out)
{
    size_t i;
    for (i = 0; i < HC_CAN_N_MESSAGES; ++i) {
        if (table[i].id == id) {
            if (index_out) {
                *index_out = i;
            }
            return &table[i];
        }
    }
    return NULL;
}

const char *hc_can_node_name(unsigned node_bit)
{
    switch (node_bit) {
    case HC_NODE_PLANT: return "PLANT";
    case HC_NODE_CONTROLLER: return "CONTROLLER";
    case HC_NODE_OPERATOR: return "OPERATOR";
    default: return NULL;
    }
}

const hc_can_signal *hc_can_signal_find(const hc_can_message *m, const char *name)
{
    size_t i;
    if (!m || !name) {
        return NULL;
    }
    for (i = 0; i < m->n_signals; ++i) {
        if (strcmp(m->signals[i].name, name) == 0) {
            return &m->signals[i];
        }
    }
    return NULL;
}

uint64_t hc_can_used_bits(const hc_can_message *m)
{
    uint64_t mask = 0;
    size_t i;
    for (i = 0; i < m->n_signals; ++i) {
        const hc_can_signal *s = &m->signals[i];
        uint64_t w = s->bit_len >= 64 ? ~(uint64_t)0 : (((uint64_t)1 << s->bit_len) - 1u);
        mask |= w << s->start_bit;
    }
    return mask;
}

/* Byte by byte: for each byte the field touches, shift the field's bits into place and mask. */
int64_t hc_can_signal_get_raw(const hc_can_signal *s, const uint8_t data[8])
{
    uint64_t v = 0;
    unsigned i = 0;
    while (i < s->bit_len) {
        unsigned bit = s->start_bit + i;
        unsigned byte = bit >> 3, off = bit & 7u;
        unsigned n = 8u - off;
        if (n > s->bit_len - i) {
            n = s->bit_len - i;
        }
        v |= (uint64_t)((data[byte] >> off) & ((1u << n) - 1u)) << i;
        i += n;
    }
    if (s->is_signed && s->bit_len < 64 && (v >> (s->bit_len - 1u)) & 1u) {
        v |= ~(uint64_t)0 << s->bit_len; /* sign-extend */
    }
    return (int64_t)v;
}

void hc_can_signal_put_raw(const hc_can_signal *s, uint8_t data[8], int64_t raw)
{
    uint64_t v = (uint64_t)raw;
    unsigned i = 0;
    while (i < s->bit_len) {
        unsigned bit = s->start_bit + i;
        unsigned byte = bit >> 3, off = bit & 7u;
        unsigned n = 8u - off;
        unsigned mask;
        if (n > s->bit_len - i) {
            n = s->bit_len - i;
        }
        mask = ((1u << n) - 1u) << off;
        data[byte] = (uint8_t)((data[byte] & ~mask) | (((unsigned)(v >> i) << off) & mask));
        i += n;
    }
}

int64_t hc_can_signal_to_raw(const hc_can_signal *s, float phys)
{
    float x = (phys * (float)s->scale_den - (float)s->offset_num) / (float)s->scale_num;
    x = roundf(x);
    if (!(x > (float)s->raw_min)) { /* also catches NaN; callers reject NaN before */
        return s->raw_min;
    }
    if (x >= (float)s->raw_max) {
        return s->raw_max;
    }
    return (int64_t)x;
}

float hc_can_signal_to_phys(const hc_can_signal *s, int64_t raw)
{
    return ((float)raw * (float)s->scale_num + (float)s->offset_num) / (float)s->scale_den;
}
