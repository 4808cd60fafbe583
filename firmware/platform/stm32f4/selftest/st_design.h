/* st_design.h: the compensator design the self-test runs (record and replay alike). */
#ifndef HC_ST_DESIGN_H
#define HC_ST_DESIGN_H

#include "hc_design.h"

/* The design the self-test's control-step sequence uses (see st_design.c for which). */
const hc_design *hc_st_design(void);

/* The executor over the generated design's golden vectors (st_generated.c); built only when
 * codegen's emitter is present, else hc_st_golden_available() is 0 and nothing runs. */
void hc_st_golden(void);
int hc_st_golden_available(void);

/* A small hand-written design with a closed-form response, for the executor's own check:
 * per axis i, x_i+ = x_i + ts e_i, y_i = hi_i x_i + hp_i e_i (PI: H(z) = hp + hi ts / (z - 1)). */
extern const hc_design hc_st_pi_design;
#define HC_ST_PI_HP 0.004f   /* m/s^2 per N */
#define HC_ST_PI_HI 0.04f    /* m/s^2 per N s */

#endif
