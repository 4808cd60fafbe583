/* board_f405.c: the flash image's hardware: an STM32F405 board with an 8 MHz HSE crystal
 * (e.g. Olimex STM32-H405, or a Discovery-style board) and a CAN transceiver on PB8/PB9. */
#include "stm32f4_platform.h"

const hc_stm32_hw hc_stm32_board = {
    .board = "stm32f405-8MHz-hse",
    .hse_hz = 8000000u,
    .pll_m = 4u,          /* 2 MHz VCO input */
    .pll_n = 168u,        /* 336 MHz VCO */
    .pll_p = 2u,          /* 168 MHz sysclk */
    .pll_q = 7u,          /* 48 MHz USB */
    .flash_latency_ws = 5u,
    .apb1_div = 4u,
    .apb2_div = 2u,
    .sysclk_hz = 168000000u,
    .wait_ready = 1u,
    .ready_timeout = 1000000u,   /* HSE start-up is ~2 ms; this is > 20 ms at 168 MHz */
    .can_gpio = GPIOB,
    .can_gpio_rcc_bit = RCC_AHB1ENR_GPIOBEN,
    .can_rx_pin = 8u,
    .can_tx_pin = 9u,
    .can_af = 9u,
    .can_bitrate = 1000000u,
};
