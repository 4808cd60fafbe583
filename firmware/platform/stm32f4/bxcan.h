/* bxcan.h: driver for the STM32F4 bxCAN controller (RM0090 chapter 32), classic CAN, 11-bit
 * identifiers, data frames only.
 *
 *  - Filters: identifier-list mode, 16-bit scale, four exact IDs per bank, all into FIFO 0;
 *    everything else is dropped by the hardware.
 *  - Receive: the FIFO 0 interrupt (hc_bxcan_rx0_isr) moves frames into a single-producer
 *    single-consumer ring; the main loop takes them with hc_bxcan_recv. Frames that find the
 *    ring full are dropped and counted (rx_ring_full); a hardware FIFO overrun is counted
 *    (rx_fifo_overrun).
 *  - Transmit: hc_bxcan_send puts a frame in a free mailbox and returns its number, never
 *    blocking; with all three busy it returns -EAGAIN (libopencm3's "-1") and the caller decides.
 *    TXFP=1: mailboxes go out in request order, so two frames of one step keep their order.
 *  - Bus-off: automatic bus-off management (ABOM=1) lets the controller rejoin after 128 x 11
 *    recessive bits; the status-change interrupt (hc_bxcan_sce_isr) counts each bus-off entry,
 *    and hc_bxcan_bus_off() reports the current state so the loop can report a fault.
 *
 * The driver touches only the CAN block it is given (clocks and pins are the platform's), so
 * the host tests run it against a fake register block in RAM (tests/firmware/test_mcu_bxcan.c).
 * Register polling is bounded (cfg->wait_ready, cfg->ready_timeout): QEMU's CAN reads as zero.
 */
#ifndef HC_BXCAN_H
#define HC_BXCAN_H

#include <stdint.h>

#include "hc_can_msgs.h"
#include "stm32f4_regs.h"

#define HC_BXCAN_RING_LEN 32u     /* power of two; 32 frames = 16 sensor steps */
#define HC_BXCAN_MAX_IDS 28u * 4u /* 28 filter banks of 4 IDs (CAN1 owns 14 when CAN2SB=14) */

typedef struct hc_bxcan_ring {
    volatile uint32_t head;       /* written by the producer (ISR) only */
    volatile uint32_t tail;       /* written by the consumer (main loop) only */
    hc_can_frame buf[HC_BXCAN_RING_LEN];
} hc_bxcan_ring;

typedef struct hc_bxcan_config {
    uint32_t pclk_hz;             /* APB1 clock feeding the CAN block */
    uint32_t bitrate;             /* bit/s */
    const uint16_t *accept_ids;   /* standard IDs delivered to FIFO 0 */
    unsigned n_accept_ids;        /* 1..56 (the 14 banks of CAN1) */
    uint8_t loopback;             /* 1: LBKM (self-test on a bench without a bus) */
    uint8_t wait_ready;           /* 1: wait for INAK transitions; 0: registers read as zero */
    uint32_t ready_timeout;       /* polling iterations */
} hc_bxcan_config;

typedef struct hc_bxcan {
    CAN_TypeDef *can;
    hc_bxcan_ring rx;
    volatile uint32_t rx_frames;       /* frames taken from FIFO 0 */
    volatile uint32_t rx_ring_full;    /* dropped: ring full */
    volatile uint32_t rx_fifo_overrun; /* FOVR0: the hardware FIFO overflowed */
    volatile uint32_t bus_off_events;  /* entries into bus-off */
    volatile uint32_t error_irqs;      /* status-change interrupts */
    uint32_t tx_frames;                /* frames queued in a mailbox */
    uint32_t tx_busy;                  /* sends refused: all mailboxes busy */
} hc_bxcan;

/* BTR value for pclk_hz/bitrate: the largest number of time quanta in 8..25 that divides
 * exactly, sample point as near 87.5 % as the quanta allow, SJW = 1. 0 or -EINVAL. */
int hc_bxcan_bit_timing(uint32_t pclk_hz, uint32_t bitrate, uint32_t *btr);

/* Leaves sleep, enters initialization, programs MCR (ABOM, TXFP), BTR, filters and interrupt
 * enables (FMPIE0, FOVIE0, BOFIE, ERRIE), and leaves initialization. The NVIC lines are the
 * platform's. 0, -EINVAL (config), -ETIMEDOUT (INAK never followed). */
int hc_bxcan_init(hc_bxcan *d, CAN_TypeDef *can, const hc_bxcan_config *cfg);

/* FIFO 0 interrupt: moves every pending frame into the ring. */
void hc_bxcan_rx0_isr(hc_bxcan *d);
/* Status change / error interrupt: counts bus-off entries, clears the interrupt. */
void hc_bxcan_sce_isr(hc_bxcan *d);

/* Main loop side: 1 and *f filled when a frame was waiting, 0 when the ring is empty. */
int hc_bxcan_recv(hc_bxcan *d, hc_can_frame *f);
/* 1 while frames wait in the ring (for the main loop's sleep decision). */
static inline int hc_bxcan_rx_pending(const hc_bxcan *d)
{
    return d->rx.head != d->rx.tail;
}
/* Mailbox number 0..2, -EAGAIN when all three are busy, -EINVAL for a bad frame (id > 0x7FF,
 * len > 8), -ENETDOWN while bus-off. */
int hc_bxcan_send(hc_bxcan *d, const hc_can_frame *f);
/* 1 while the controller is bus-off (ESR.BOFF). */
int hc_bxcan_bus_off(const hc_bxcan *d);
/* Transmit and receive error counters (ESR.TEC, ESR.REC). */
void hc_bxcan_error_counters(const hc_bxcan *d, uint8_t *tec, uint8_t *rec);

#endif
