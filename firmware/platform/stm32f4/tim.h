/* tim.h: TIM2 as the fixed-step clock (RM0090 chapter 18). The counter runs at 1 MHz
 * (PSC = timer clock / 1 MHz - 1) and overflows every period_us (ARR = period_us - 1); the
 * update interrupt (TIM2_IRQHandler -> hc_tim2_isr) marks one step due. 32-bit TIM2 lets
 * periods up to 4295 s; we use 1000 us. Clock enable and NVIC are the platform's. */
#ifndef HC_TIM_H
#define HC_TIM_H

#include <stdint.h>

#include "stm32f4_regs.h"

/* 0, or -EINVAL when tim_clk_hz is not a multiple of 1 MHz or period_us is 0. */
int hc_tim_step_init(TIM_TypeDef *tim, uint32_t tim_clk_hz, uint32_t period_us);
void hc_tim_start(TIM_TypeDef *tim);
/* Update interrupt: clears UIF; returns 1 when it was an update event. */
int hc_tim_isr_ack(TIM_TypeDef *tim);

#endif
