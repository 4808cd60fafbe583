/* hc_fault.h: latched control fault codes. They go on the wire (heartbeat/status frames) and
 * into logs: the values are explicit and NEVER renumbered; add new codes at the end.
 * A fault is latched only while the controller is energized (ARMED or RUNNING); while DISABLED a
 * violation is recorded (hc_ctrl.last_violation) and blocks ARM, but nothing is latched.
 * Leaving FAULT takes HC_CTRL_CMD_CLEAR_FAULT. The safe output in FAULT is described in
 * hc_ctrl.h and firmware/README.md.
 */
#ifndef HC_FAULT_H
#define HC_FAULT_H

typedef enum hc_fault_code {
    HC_FAULT_NONE = 0,
    HC_FAULT_SENSOR_NONFINITE = 1,  /* a sensor value is NaN or infinite */
    HC_FAULT_Q_RANGE = 2,           /* a joint angle outside [q_min_rad, q_max_rad] */
    HC_FAULT_QD_RANGE = 3,          /* a joint rate beyond qd_max_rad_s */
    HC_FAULT_F_RANGE = 4,           /* a force component beyond f_max_n */
    HC_FAULT_SENSOR_TIMEOUT = 5,    /* more than max_missed_steps consecutive steps without data */
    HC_FAULT_SENSOR_COUNTER = 6,    /* sensor step counter repeated (not advancing) */
    HC_FAULT_SINGULAR = 7,          /* |sin q2| below sin_q2_min: J^-1 of eq 4 ill-conditioned */
    HC_FAULT_OUTPUT_NONFINITE = 8,  /* the law produced a non-finite torque or state */
    HC_FAULT_BUS_OFF = 9,           /* reported by the platform: CAN controller bus-off */
    HC_FAULT_OVERRUN = 10,          /* reported by the platform: step deadline overruns */
    HC_FAULT_PLATFORM = 11,         /* reported by the platform: other port failure */
    HC_FAULT_F_RATE = 12,           /* force changed faster than the stiffest surface allows at
                                       the measured speed (hc_plaus.h) */
    HC_FAULT_F_STUCK = 13,          /* force reading identical while the setpoint moved (hc_plaus.h) */
    HC_FAULT_CONTACT_LOST = 14      /* unloaded past where the surface was, still pressing (hc_ctrl.h) */
} hc_fault_code;

#define HC_FAULT_COUNT 15

/* Short stable name ("SENSOR_TIMEOUT"), "UNKNOWN" for values outside the enum. */
const char *hc_fault_name(int code);

#endif
