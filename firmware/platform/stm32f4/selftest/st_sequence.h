/* st_sequence.h: the recorded sensor sequence the self-test replays through the control step.
 * The data are generated at build time by mcu-selftest-record (record.c) into
 * $(BUILD)/mcu/gen/st_sequence.c: the host build of the core in closed loop with plant.c,
 * running scenario.c, with every sensor sample packed into its two CAN frames (can/proto) and
 * unpacked again on the controller side, as on the bus. The frames are bytes, so host and MCU
 * replay exactly the same inputs; the recorded torques are C99 hex float literals (exact). */
#ifndef HC_ST_SEQUENCE_H
#define HC_ST_SEQUENCE_H

#include <stdint.h>

#include "hc_can_msgs.h"

typedef struct hc_st_sample {
    hc_can_frame sensor[2]; /* the step's SENSOR_1 and SENSOR_2 frames, as on the bus */
    float tau_nm[2];        /* the torque the recording's core computed from them */
} hc_st_sample;

extern const hc_st_sample hc_st_sequence[];
extern const unsigned hc_st_sequence_len;
extern const char hc_st_sequence_design[];   /* design name the recording ran */

#endif
