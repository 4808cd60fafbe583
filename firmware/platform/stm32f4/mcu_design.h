/* mcu_design.h: which generated compensator the flash image runs. Defined by a one-line
 * generated file ($(BUILD)/mcu/gen/mcu_design.c, from MCU_DESIGN in mcu.mk, default
 * lee_yae_example: `const hc_design *hc_mcu_design(void) { return &<name>_design; }`). */
#ifndef HC_MCU_DESIGN_H
#define HC_MCU_DESIGN_H

#include "hc_design.h"

const hc_design *hc_mcu_design(void);

#endif
