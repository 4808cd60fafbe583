/* st_sequence.h: the recorded sensor sequence the self-test replays through the control step.
 * The data are generated at build time by mcu-selftest-record (record.c) into
 * $(BUILD)/mcu/gen/st_sequence.c: the host build of the core in closed loop with plant.c,
 * running scenario.c. Floats are written as C99 hex literals, so host and MCU replay exactly
 * the same inputs. */
#ifndef HC_ST_SEQUENCE_H
#define HC_ST_SEQUENCE_H

#include <stdint.h>

typedef struct hc_st_sample {
    uint8_t seq;            /* sensor step counter, mod 16 */
    float q_rad[2];         /* sensor sample of step k */
    float qd_rad_s[2];
    float f_n[2];
    float tau_nm[2];        /* the torque the recording's core computed from it */
} hc_st_sample;

extern const hc_st_sample hc_st_sequence[];
extern const unsigned hc_st_sequence_len;
extern const char hc_st_sequence_design[];   /* design name the recording ran */

#endif
