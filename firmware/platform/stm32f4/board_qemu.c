/* board_qemu.c: QEMU's netduinoplus2 (STM32F405). Same clock tree as the Netduino Plus 2's
 * 25 MHz crystal, but QEMU models RCC, GPIO and CAN as unimplemented registers that read as
 * zero, so wait_ready = 0: writes go out, nothing polls a ready flag that never sets. */
#include "stm32f4_platform.h"

const hc_stm32_hw hc_stm32_board = {
    .board = "qemu-netduinoplus2",
    .hse_hz = 25000000u,
    .pll_m = 25u,         /* 1 MHz VCO input */
    .pll_n = 336u,
    .pll_p = 2u,
    .pll_q = 7u,
    .flash_latency_ws = 5u,
    .apb1_div = 4u,
    .apb2_div = 2u,
    .sysclk_hz = 168000000u,
    .wait_ready = 0u,
    .ready_timeout = 0u,
    .can_gpio = GPIOB,
    .can_gpio_rcc_bit = RCC_AHB1ENR_GPIOBEN,
    .can_rx_pin = 8u,
    .can_tx_pin = 9u,
    .can_af = 9u,
    .can_bitrate = 1000000u,
};
