/* scenario.h: the self-test's operator script, shared by the recorder (closed loop on the
 * host) and the replay (host and MCU), so both apply the same commands at the same steps.
 * Start at the paper's configuration q = (60 deg, -120 deg), x = (2, 0); the wall is 10 mm
 * below. ARM at step 1, RUN at step 2, and at step 3 a 0.4 s ramp of x_d to 1 mm below the
 * wall and of f_d to (0, -10 N) (pressing down with 10 N): free motion, contact, regulation.
 */
#ifndef HC_ST_SCENARIO_H
#define HC_ST_SCENARIO_H

#include <stdint.h>

#include "hc_can_msgs.h"
#include "hc_ctrl.h"

#define HC_ST_SCENARIO_STEPS 1200u
#define HC_ST_Q0_RAD {1.04719755f, -2.09439510f}
#define HC_ST_Z_SURFACE_M (-0.010f)
#define HC_ST_WALL_E_N_M 1.0e5f

/* Applies the commands due before step k; returns how many failed (0 expected). */
int hc_st_scenario_apply(hc_ctrl *c, uint32_t k);

/* Controller side of the bus for one step: unpack the two sensor frames into a core input
 * (fresh = 0 when unpack refuses them). Returns the unpack result (0 or a negative errno). */
int hc_st_input_from_frames(const hc_can_frame f[2], hc_ctrl_input *in);

/* The torque frame answering a step (controller's own counter tx_seq). Returns pack's result. */
int hc_st_torque_frame(const hc_ctrl_output *out, uint8_t tx_seq, hc_can_frame *f);

#endif
