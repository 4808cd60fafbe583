/* stm32f4_platform.h: the STM32F405 platform layer below the portable core and glue.
 *
 * Hardware differences between images are data, not #ifdefs: each image links exactly one
 * `const hc_stm32_hw hc_stm32_board` (board_f405.c for the flash image, board_qemu.c for the
 * QEMU netduinoplus2 self-test, whose RCC/GPIO/CAN registers read as zero so nothing may poll
 * a ready flag there). Drivers take the config and a peripheral base address.
 */
#ifndef HC_STM32F4_PLATFORM_H
#define HC_STM32F4_PLATFORM_H

#include <stdint.h>

#include "stm32f4_regs.h"

typedef struct hc_stm32_hw {
    const char *board;
    uint32_t hse_hz;          /* crystal; the PLL below turns it into sysclk */
    uint8_t pll_m;            /* VCO in = hse / m (1..2 MHz; 2 MHz keeps jitter low) */
    uint16_t pll_n;           /* VCO out = VCO in * n (100..432 MHz) */
    uint8_t pll_p;            /* sysclk = VCO out / p, p in {2, 4, 6, 8} */
    uint8_t pll_q;            /* USB/SDIO clock = VCO out / q */
    uint8_t flash_latency_ws; /* RM0090 table 10: 5 wait states at 168 MHz, 2.7..3.6 V */
    uint8_t apb1_div;         /* 4: APB1 42 MHz (max 42), timers 84 MHz */
    uint8_t apb2_div;         /* 2: APB2 84 MHz */
    uint32_t sysclk_hz;       /* the result, stated, and checked by hc_clock_check() */
    uint8_t wait_ready;       /* 1: poll HSERDY/PLLRDY/SWS and CAN INAK; 0: registers read 0 */
    uint32_t ready_timeout;   /* polling iterations before giving up with -ETIMEDOUT */
    /* CAN1 pins and bit timing */
    GPIO_TypeDef *can_gpio;
    uint32_t can_gpio_rcc_bit;/* RCC_AHB1ENR_GPIOxEN of can_gpio */
    uint8_t can_rx_pin;
    uint8_t can_tx_pin;
    uint8_t can_af;           /* AF9 for CAN1 */
    uint32_t can_bitrate;     /* bit/s */
} hc_stm32_hw;

extern const hc_stm32_hw hc_stm32_board;

/* Derived clocks of a config. */
static inline uint32_t hc_stm32_apb1_hz(const hc_stm32_hw *hw) { return hw->sysclk_hz / hw->apb1_div; }
/* Timers on APB1 run at 2 x APB1 when the APB1 prescaler is not 1 (RM0090 figure 21). */
static inline uint32_t hc_stm32_tim_apb1_hz(const hc_stm32_hw *hw)
{
    return hw->apb1_div == 1 ? hc_stm32_apb1_hz(hw) : 2u * hc_stm32_apb1_hz(hw);
}

/* Checks the config's arithmetic (VCO ranges, p, the stated sysclk); 0 or -EINVAL. */
int hc_clock_check(const hc_stm32_hw *hw);
/* Voltage scale 1, HSE, PLL, flash wait states and caches, bus prescalers, switch to PLL.
 * 0, -EINVAL (bad config) or -ETIMEDOUT (a ready flag never came). */
int hc_clock_init(const hc_stm32_hw *hw);

/* Image hooks, defined by the image (flight main.c or the self-test). */
void hc_stm32_fault(uint32_t exception, const uint32_t *frame);   /* from Default_Handler */
void hc_stm32_halt(void) __attribute__((noreturn));                /* main returned */

#endif
