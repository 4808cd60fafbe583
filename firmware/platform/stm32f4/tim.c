/* tim.c: see tim.h. */
#include "tim.h"

#include <errno.h>

int hc_tim_step_init(TIM_TypeDef *tim, uint32_t tim_clk_hz, uint32_t period_us)
{
    if (period_us == 0u || tim_clk_hz == 0u || tim_clk_hz % 1000000u != 0u) {
        return -EINVAL;
    }
    tim->CR1 = TIM_CR1_URS;                 /* only overflow raises the update interrupt */
    tim->PSC = tim_clk_hz / 1000000u - 1u;
    tim->ARR = period_us - 1u;
    tim->EGR = TIM_EGR_UG;                  /* load PSC/ARR now */
    tim->SR = 0u;
    tim->DIER = TIM_DIER_UIE;
    return 0;
}

void hc_tim_start(TIM_TypeDef *tim)
{
    tim->CNT = 0u;
    tim->CR1 |= TIM_CR1_CEN;
}

int hc_tim_isr_ack(TIM_TypeDef *tim)
{
    if ((tim->SR & TIM_SR_UIF) == 0u) {
        return 0;
    }
    tim->SR = ~TIM_SR_UIF;                  /* rc_w0 */
    return 1;
}
