/* st_design_pi.c: hc_st_design() = the hand-written PI design, for builds without codegen's
 * emitter; there are then no golden vectors (the self-test says so in an "i" line). */
#include "st_design.h"

const hc_design *hc_st_design(void)
{
    return &hc_st_pi_design;
}

int hc_st_golden_available(void)
{
    return 0;
}

void hc_st_golden(void)
{
}
