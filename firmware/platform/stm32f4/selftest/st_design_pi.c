/* st_design_pi.c: hc_st_design() = the hand-written PI design (no generated design linked). */
#include "st_design.h"

const hc_design *hc_st_design(void)
{
    return &hc_st_pi_design;
}
