/* main.c: the flash image. One STM32F405 running the portable core and glue (firmware/glue
 * hc_app, the same glue fw-linux runs) at the design's fixed step:
 *
 *   TIM2 update (every ts)  -> g_ticks++                       (priority 2)
 *   CAN1 RX FIFO 0          -> frames into the bxCAN ring      (priority 1)
 *   CAN1 status change      -> bus-off counted                 (priority 1)
 *   main loop (thread mode): sleep until an interrupt; hand every received frame to hc_app_rx;
 *     when a tick is due, run hc_app_step (which sends the torque frame echoing the sample's
 *     counter), report skipped ticks as overruns and a new bus-off as HC_FAULT_BUS_OFF.
 *
 * Timing: the step runs at the tick after the sample arrived (realtime mode); the torque frame
 * leaves within the step, so it acts from the plant's next step (delay_steps = 1, as designed).
 * A hard fault or a panic stops the timer and takes the CAN controller off the bus: the plant
 * sees the torque frames stop and applies its own timeout (no torque is better than a wrong one).
 */
#include <stdint.h>

#include "bkpsram.h"
#include "bxcan.h"
#include "hc_app.h"
#include "hc_port.h"
#include "hc_secoc_key.h"
#include "mcu_design.h"
#include "stm32f4_platform.h"
#include "tim.h"

static hc_bxcan g_can;
static hc_app g_app;
static volatile uint32_t g_ticks;
static uint32_t g_period_us;

/* The CAN IDs the controller receives (can/proto/hc_can_msgs.h); all else is filtered out. */
static const uint16_t k_rx_ids[] = {
    HC_CAN_ID_SENSOR_1, HC_CAN_ID_SENSOR_2, HC_CAN_ID_CMD_MODE, HC_CAN_ID_CMD_X_D,
    HC_CAN_ID_CMD_Z_D,  HC_CAN_ID_CMD_FX_D, HC_CAN_ID_CMD_FZ_D,
};

void TIM2_IRQHandler(void)
{
    if (hc_tim_isr_ack(TIM2)) {
        ++g_ticks;
    }
}

void CAN1_RX0_IRQHandler(void)
{
    hc_bxcan_rx0_isr(&g_can);
}

void CAN1_SCE_IRQHandler(void)
{
    hc_bxcan_sce_isr(&g_can);
}

/* Off the bus, nothing more: the safe reaction of an image that cannot trust itself. */
static void __attribute__((noreturn)) stop_outputs(void)
{
    __asm__ volatile("cpsid i" ::: "memory");
    TIM2->CR1 &= ~TIM_CR1_CEN;
    CAN1->TSR = CAN_TSR_ABRQ0 | (CAN_TSR_ABRQ0 << 8) | (CAN_TSR_ABRQ0 << 16); /* abort mailboxes */
    CAN1->MCR |= CAN_MCR_INRQ;                                                  /* leave the bus */
    for (;;) {
        __asm__ volatile("wfi");
    }
}

void hc_stm32_fault(uint32_t exception, const uint32_t *frame)
{
    (void)exception;
    (void)frame;
    stop_outputs();
}

void hc_stm32_halt(void)
{
    stop_outputs();
}

static int port_send(void *ctx, const hc_can_frame *f)
{
    const int rc = hc_bxcan_send((hc_bxcan *)ctx, f);
    return rc < 0 ? rc : 0;
}

/* Microseconds since start: ticks x period + the 1 MHz counter, read consistently. */
static uint64_t port_time_us(void *ctx)
{
    (void)ctx;
    uint32_t t, cnt;
    do {
        t = g_ticks;
        cnt = TIM2->CNT;
    } while (t != g_ticks);
    return (uint64_t)t * g_period_us + cnt;
}

static void port_panic(void *ctx, const char *why)
{
    (void)ctx;
    (void)why;
    stop_outputs();
}

static void pins_init(const hc_stm32_hw *hw)
{
    GPIO_TypeDef *g = hw->can_gpio;
    RCC->AHB1ENR |= hw->can_gpio_rcc_bit;
    const unsigned pins[2] = {hw->can_rx_pin, hw->can_tx_pin};
    for (unsigned i = 0; i < 2u; ++i) {
        const unsigned p = pins[i];
        g->MODER = (g->MODER & ~(3u << (2u * p))) | (GPIO_MODER_AF << (2u * p));
        g->OSPEEDR |= 3u << (2u * p);
        g->AFR[p >> 3] = (g->AFR[p >> 3] & ~(0xFu << (4u * (p & 7u)))) |
                         ((uint32_t)hw->can_af << (4u * (p & 7u)));
    }
    g->PUPDR = (g->PUPDR & ~(3u << (2u * hw->can_rx_pin))) | (1u << (2u * hw->can_rx_pin));
}

int main(void)
{
    const hc_stm32_hw *hw = &hc_stm32_board;
    if (hc_clock_init(hw) < 0) {
        stop_outputs();
    }
    SCB->VTOR = 0x08000000u;
    RCC->APB1ENR |= RCC_APB1ENR_CAN1EN | RCC_APB1ENR_TIM2EN;
    pins_init(hw);

    const hc_bxcan_config can_cfg = {
        hc_stm32_apb1_hz(hw), hw->can_bitrate, k_rx_ids, sizeof k_rx_ids / sizeof k_rx_ids[0],
        0u, hw->wait_ready, hw->ready_timeout,
    };
    if (hc_bxcan_init(&g_can, CAN1, &can_cfg) < 0) {
        stop_outputs();
    }

    const hc_design *design = hc_mcu_design();
    g_period_us = (uint32_t)(design->ts_s * 1.0e6f + 0.5f);
    const hc_port port = {&g_can, port_send, port_time_us, port_panic};
    hc_app_config app_cfg;
    hc_app_config_default(&app_cfg, design);
    app_cfg.secoc_key = hc_secoc_key;   /* provisioned at build time (HC_KEY_FILE) */
    /* the boot epoch, durable before the first frame is read (bkpsram.h); a store that cannot
     * give one leaves HC_BOOT_EPOCH_NONE: every command of this boot is refused */
    if (hc_bkpsram_enable(hw->wait_ready, hw->ready_timeout) < 0 ||
        hc_bkpsram_epoch((volatile uint32_t *)BKPSRAM_BASE, &app_cfg.boot_epoch) < 0) {
        app_cfg.boot_epoch = HC_BOOT_EPOCH_NONE;
    }
    if (hc_app_init(&g_app, &app_cfg, &port) < 0 ||
        hc_tim_step_init(TIM2, hc_stm32_tim_apb1_hz(hw), g_period_us) < 0) {
        stop_outputs();
    }
    hc_nvic_enable(CAN1_RX0_IRQn, 1u);
    hc_nvic_enable(CAN1_SCE_IRQn, 1u);
    hc_nvic_enable(TIM2_IRQn, 2u);
    hc_tim_start(TIM2);

    uint32_t done = g_ticks, bus_off_seen = 0;
    for (;;) {
        hc_can_frame f;
        while (hc_bxcan_recv(&g_can, &f) == 1) {
            (void)hc_app_rx(&g_app, &f);
        }
        const uint32_t bus_off = g_can.bus_off_events;
        if (bus_off != bus_off_seen) {
            bus_off_seen = bus_off;
            hc_ctrl_report_fault(&g_app.ctrl, HC_FAULT_BUS_OFF);
        }
        const uint32_t now = g_ticks;
        if (now != done) {
            for (uint32_t missed = now - done - 1u; missed > 0u; --missed) {
                hc_app_report_overrun(&g_app);   /* ticks that passed without a step */
            }
            done = now;
            hc_app_step(&g_app);
            continue;   /* a frame may have come during the step */
        }
        /* Sleep only if nothing came since the checks above: with PRIMASK set an interrupt
         * still wakes WFI, and runs once interrupts are enabled again. */
        __asm__ volatile("cpsid i" ::: "memory");
        if (!hc_bxcan_rx_pending(&g_can) && g_ticks == done) {
            __asm__ volatile("dsb\n\twfi" ::: "memory");
        }
        __asm__ volatile("cpsie i" ::: "memory");
    }
}
