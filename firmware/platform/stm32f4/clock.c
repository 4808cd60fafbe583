/* clock.c: STM32F405 clock tree, RM0090 section 7.2 and 7.3. */
#include <errno.h>

#include "stm32f4_platform.h"

int hc_clock_check(const hc_stm32_hw *hw)
{
    if (hw->pll_m < 2u || hw->pll_m > 63u || hw->pll_n < 50u || hw->pll_n > 432u) {
        return -EINVAL;
    }
    if (hw->pll_p != 2u && hw->pll_p != 4u && hw->pll_p != 6u && hw->pll_p != 8u) {
        return -EINVAL;
    }
    if (hw->pll_q < 2u || hw->pll_q > 15u || hw->flash_latency_ws > 7u) {
        return -EINVAL;
    }
    const uint32_t vco_in = hw->hse_hz / hw->pll_m;
    const uint32_t vco_out = vco_in * hw->pll_n;
    if (vco_in < 1000000u || vco_in > 2000000u || vco_out < 100000000u || vco_out > 432000000u) {
        return -EINVAL;
    }
    if (vco_out / hw->pll_p != hw->sysclk_hz || hw->sysclk_hz > 168000000u) {
        return -EINVAL;
    }
    if (hc_stm32_apb1_hz(hw) > 42000000u || hw->sysclk_hz / hw->apb2_div > 84000000u) {
        return -EINVAL;
    }
    return 0;
}

static uint32_t ppre_bits(uint8_t div)
{
    switch (div) {
    case 2: return 4u;
    case 4: return 5u;
    case 8: return 6u;
    case 16: return 7u;
    default: return 0u; /* /1 */
    }
}

/* Polls `reg & mask == want` when the config says the flags are real. */
static int wait_flag(const hc_stm32_hw *hw, volatile uint32_t *reg, uint32_t mask, uint32_t want)
{
    if (!hw->wait_ready) {
        return 0;
    }
    for (uint32_t i = 0; i < hw->ready_timeout; ++i) {
        if ((*reg & mask) == want) {
            return 0;
        }
    }
    return -ETIMEDOUT;
}

int hc_clock_init(const hc_stm32_hw *hw)
{
    int rc = hc_clock_check(hw);
    if (rc < 0) {
        return rc;
    }
    RCC->APB1ENR |= RCC_APB1ENR_PWREN;
    PWR->CR |= PWR_CR_VOS;
    RCC->CR |= RCC_CR_HSEON;
    if ((rc = wait_flag(hw, &RCC->CR, RCC_CR_HSERDY, RCC_CR_HSERDY)) < 0) {
        return rc;
    }
    RCC->PLLCFGR = ((uint32_t)hw->pll_m << RCC_PLLCFGR_PLLM_Pos) |
                   ((uint32_t)hw->pll_n << RCC_PLLCFGR_PLLN_Pos) |
                   ((uint32_t)(hw->pll_p / 2u - 1u) << RCC_PLLCFGR_PLLP_Pos) |
                   RCC_PLLCFGR_PLLSRC_HSE | ((uint32_t)hw->pll_q << RCC_PLLCFGR_PLLQ_Pos);
    RCC->CR |= RCC_CR_PLLON;
    if ((rc = wait_flag(hw, &RCC->CR, RCC_CR_PLLRDY, RCC_CR_PLLRDY)) < 0) {
        return rc;
    }
    /* Wait states before raising the clock (RM0090 section 3.5.1). */
    FLASH->ACR = FLASH_ACR_ICEN | FLASH_ACR_DCEN | FLASH_ACR_PRFTEN | hw->flash_latency_ws;
    RCC->CFGR = (0u << RCC_CFGR_HPRE_Pos) | (ppre_bits(hw->apb1_div) << RCC_CFGR_PPRE1_Pos) |
                (ppre_bits(hw->apb2_div) << RCC_CFGR_PPRE2_Pos) | RCC_CFGR_SW_PLL;
    return wait_flag(hw, &RCC->CFGR, RCC_CFGR_SWS_Msk, RCC_CFGR_SWS_PLL);
}
