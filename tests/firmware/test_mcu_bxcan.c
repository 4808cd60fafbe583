/* test_mcu_bxcan.c: the STM32F4 bxCAN and TIM2 drivers against fake register blocks in RAM.
 * Truth is RM0090: the register images each operation must leave (bit positions from the
 * manual, not from the driver's own macros where a literal is clearer), the bit rate and
 * sample point a BTR value means, and the ring's order and drop counting. */
#include <errno.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "bxcan.h"
#include "tim.h"

static CAN_TypeDef g_can;
static hc_bxcan g_drv;
static const uint16_t k_ids[] = {0x010, 0x011, 0x080, 0x081, 0x082};

static hc_bxcan_config cfg_default(void)
{
    hc_bxcan_config c = {42000000u, 1000000u, k_ids, 5u, 0u, 0u, 0u};
    return c;
}

static int setup(void **state)
{
    (void)state;
    memset(&g_can, 0, sizeof g_can);
    memset(&g_drv, 0, sizeof g_drv);
    return 0;
}

/* RM0090 32.7.7: bit time = (BRP+1) x (1 + (TS1+1) + (TS2+1)) / pclk, sample after 1 + TS1+1. */
static void decode_btr(uint32_t btr, uint32_t pclk, double *bitrate, double *sample)
{
    const uint32_t brp = (btr & 0x3FFu) + 1u, ts1 = ((btr >> 16) & 0xFu) + 1u,
                   ts2 = ((btr >> 20) & 0x7u) + 1u;
    *bitrate = (double)pclk / (double)(brp * (1u + ts1 + ts2));
    *sample = (double)(1u + ts1) / (double)(1u + ts1 + ts2);
}

static void test_bit_timing_exact_rates(void **state)
{
    (void)state;
    const uint32_t rates[] = {1000000u, 500000u, 250000u, 125000u};
    for (unsigned i = 0; i < 4; ++i) {
        uint32_t btr = 0;
        assert_int_equal(hc_bxcan_bit_timing(42000000u, rates[i], &btr), 0);
        double br, sp;
        decode_btr(btr, 42000000u, &br, &sp);
        print_message("  %u bit/s: BTR 0x%08x -> %.1f bit/s, sample point %.1f %%\n", rates[i], btr,
                      br, 100.0 * sp);
        assert_true(br == (double)rates[i]);
        assert_true(sp >= 0.80 && sp <= 0.90);
        assert_int_equal(btr >> 24, 0); /* SJW = 1, no loopback/silent */
    }
    /* 1 Mbit/s from 42 MHz: 3 x 14 quanta, sample point 12/14 (the common choice) */
    uint32_t btr = 0;
    assert_int_equal(hc_bxcan_bit_timing(42000000u, 1000000u, &btr), 0);
    assert_int_equal(btr, (2u << 0) | (10u << 16) | (1u << 20));
}

static void test_bit_timing_rejects_inexact(void **state)
{
    (void)state;
    uint32_t btr = 0xDEADBEEFu;
    assert_int_equal(hc_bxcan_bit_timing(42000000u, 1100000u, &btr), -EINVAL);
    assert_int_equal(hc_bxcan_bit_timing(42000000u, 0u, &btr), -EINVAL);
    assert_int_equal(hc_bxcan_bit_timing(42000000u, 1000000u, NULL), -EINVAL);
    assert_int_equal(btr, 0xDEADBEEFu);
}

static void test_init_registers(void **state)
{
    (void)state;
    hc_bxcan_config c = cfg_default();
    assert_int_equal(hc_bxcan_init(&g_drv, &g_can, &c), 0);
    /* out of init and sleep; ABOM (bit 6) and TXFP (bit 2) */
    assert_int_equal(g_can.MCR, (1u << 6) | (1u << 2));
    assert_int_equal(g_can.BTR, (2u << 0) | (10u << 16) | (1u << 20));
    /* two banks, list mode, 16-bit, FIFO 0, active; FINIT cleared, CAN2SB = 14 */
    assert_int_equal(g_can.FM1R, 0x3u);
    assert_int_equal(g_can.FS1R, 0u);
    assert_int_equal(g_can.FFA1R, 0u);
    assert_int_equal(g_can.FA1R, 0x3u);
    assert_int_equal(g_can.FMR, 14u << 8);
    /* 16-bit filter = STID << 5; two per register, low half first; last bank padded */
    assert_int_equal(g_can.sFilterRegister[0].FR1, (0x010u << 5) | (0x011u << 21));
    assert_int_equal(g_can.sFilterRegister[0].FR2, (0x080u << 5) | (0x081u << 21));
    assert_int_equal(g_can.sFilterRegister[1].FR1, (0x082u << 5) | (0x082u << 21));
    assert_int_equal(g_can.sFilterRegister[1].FR2, (0x082u << 5) | (0x082u << 21));
    /* FMPIE0 (1), FOVIE0 (3), BOFIE (10), ERRIE (15) */
    assert_int_equal(g_can.IER, (1u << 1) | (1u << 3) | (1u << 10) | (1u << 15));
}

static void test_init_loopback(void **state)
{
    (void)state;
    hc_bxcan_config c = cfg_default();
    c.loopback = 1u;
    assert_int_equal(hc_bxcan_init(&g_drv, &g_can, &c), 0);
    assert_int_equal(g_can.BTR >> 30, 1u); /* LBKM bit 30 */
}

static void test_init_times_out_instead_of_hanging(void **state)
{
    (void)state;
    hc_bxcan_config c = cfg_default();
    c.wait_ready = 1u;
    c.ready_timeout = 1000u; /* INAK of the fake block never sets */
    assert_int_equal(hc_bxcan_init(&g_drv, &g_can, &c), -ETIMEDOUT);
}

static void test_init_rejects_bad_config(void **state)
{
    (void)state;
    hc_bxcan_config c = cfg_default();
    c.n_accept_ids = 0u;
    assert_int_equal(hc_bxcan_init(&g_drv, &g_can, &c), -EINVAL);
    const uint16_t bad[] = {0x800};
    c = cfg_default();
    c.accept_ids = bad;
    c.n_accept_ids = 1u;
    assert_int_equal(hc_bxcan_init(&g_drv, &g_can, &c), -EINVAL);
    c = cfg_default();
    c.bitrate = 999999u;
    assert_int_equal(hc_bxcan_init(&g_drv, &g_can, &c), -EINVAL);
    assert_int_equal(g_can.MCR, 0u); /* nothing touched */
}

static void test_send_mailboxes(void **state)
{
    (void)state;
    hc_bxcan_config c = cfg_default();
    assert_int_equal(hc_bxcan_init(&g_drv, &g_can, &c), 0);
    const hc_can_frame f = {0x020u, 7u, {0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x00}};
    g_can.TSR = (1u << 26) | (1u << 27) | (1u << 28); /* all empty */
    assert_int_equal(hc_bxcan_send(&g_drv, &f), 0);
    assert_int_equal(g_can.sTxMailBox[0].TIR, (0x020u << 21) | 1u);
    assert_int_equal(g_can.sTxMailBox[0].TDTR, 7u);
    assert_int_equal(g_can.sTxMailBox[0].TDLR, 0x44332211u);
    assert_int_equal(g_can.sTxMailBox[0].TDHR, 0x00776655u);
    g_can.TSR = (1u << 28);
    assert_int_equal(hc_bxcan_send(&g_drv, &f), 2);
    g_can.TSR = 0u;
    assert_int_equal(hc_bxcan_send(&g_drv, &f), -EAGAIN);
    assert_int_equal(g_drv.tx_busy, 1u);
    assert_int_equal(g_drv.tx_frames, 2u);
    g_can.TSR = (1u << 26);
    g_can.ESR = 1u << 2; /* BOFF */
    assert_int_equal(hc_bxcan_send(&g_drv, &f), -ENETDOWN);
    assert_int_equal(hc_bxcan_bus_off(&g_drv), 1);
    g_can.ESR = 0u;
    const hc_can_frame bad_id = {0x800u, 1u, {0}}, bad_len = {0x20u, 9u, {0}};
    assert_int_equal(hc_bxcan_send(&g_drv, &bad_id), -EINVAL);
    assert_int_equal(hc_bxcan_send(&g_drv, &bad_len), -EINVAL);
}

/* Puts one frame in the fake FIFO 0 output mailbox and raises FMP0 = 1. */
static void fake_rx(uint32_t id, uint8_t len, uint32_t lo, uint32_t hi, uint32_t extra_rir)
{
    g_can.sFIFOMailBox[0].RIR = (id << 21) | extra_rir;
    g_can.sFIFOMailBox[0].RDTR = len;
    g_can.sFIFOMailBox[0].RDLR = lo;
    g_can.sFIFOMailBox[0].RDHR = hi;
    g_can.RF0R = 1u;
}

static void test_rx_into_ring(void **state)
{
    (void)state;
    hc_bxcan_config c = cfg_default();
    assert_int_equal(hc_bxcan_init(&g_drv, &g_can, &c), 0);
    hc_can_frame f;
    assert_int_equal(hc_bxcan_recv(&g_drv, &f), 0);
    fake_rx(0x011u, 8u, 0x04030201u, 0x08070605u, 0u);
    hc_bxcan_rx0_isr(&g_drv);
    assert_int_equal(g_can.RF0R, 1u << 5); /* RFOM0 written: mailbox released */
    assert_int_equal(hc_bxcan_recv(&g_drv, &f), 1);
    assert_int_equal(f.id, 0x011u);
    assert_int_equal(f.len, 8u);
    const uint8_t want[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    assert_memory_equal(f.data, want, 8);
    assert_int_equal(hc_bxcan_recv(&g_drv, &f), 0);
    /* extended or remote frames are never delivered */
    fake_rx(0x011u, 8u, 0u, 0u, 1u << 2);
    hc_bxcan_rx0_isr(&g_drv);
    fake_rx(0x011u, 0u, 0u, 0u, 1u << 1);
    hc_bxcan_rx0_isr(&g_drv);
    assert_int_equal(hc_bxcan_recv(&g_drv, &f), 0);
    assert_int_equal(g_drv.rx_frames, 3u);
}

static void test_rx_ring_full_drops_and_counts(void **state)
{
    (void)state;
    hc_bxcan_config c = cfg_default();
    assert_int_equal(hc_bxcan_init(&g_drv, &g_can, &c), 0);
    for (uint32_t i = 0; i < HC_BXCAN_RING_LEN + 8u; ++i) {
        fake_rx(0x010u, 4u, i, 0u, 0u);
        hc_bxcan_rx0_isr(&g_drv);
    }
    assert_int_equal(g_drv.rx_ring_full, 8u);
    hc_can_frame f;
    for (uint32_t i = 0; i < HC_BXCAN_RING_LEN; ++i) {
        assert_int_equal(hc_bxcan_recv(&g_drv, &f), 1);
        assert_int_equal(f.data[0], (uint8_t)i); /* oldest first, the newest 8 dropped */
    }
    assert_int_equal(hc_bxcan_recv(&g_drv, &f), 0);
    /* the ring works across the index wrap */
    fake_rx(0x010u, 1u, 0xAAu, 0u, 0u);
    hc_bxcan_rx0_isr(&g_drv);
    assert_int_equal(hc_bxcan_recv(&g_drv, &f), 1);
    assert_int_equal(f.data[0], 0xAAu);
}

static void test_fifo_overrun_and_bus_off_counted(void **state)
{
    (void)state;
    hc_bxcan_config c = cfg_default();
    assert_int_equal(hc_bxcan_init(&g_drv, &g_can, &c), 0);
    g_can.RF0R = (1u << 4) | (1u << 3); /* FOVR0 | FULL0, nothing pending */
    hc_bxcan_rx0_isr(&g_drv);
    assert_int_equal(g_drv.rx_fifo_overrun, 1u);
    g_can.ESR = 1u << 2;
    hc_bxcan_sce_isr(&g_drv);
    assert_int_equal(g_drv.bus_off_events, 1u);
    g_can.ESR = (200u << 16) | (17u << 24);
    uint8_t tec, rec;
    hc_bxcan_error_counters(&g_drv, &tec, &rec);
    assert_int_equal(tec, 200u);
    assert_int_equal(rec, 17u);
}

static void test_tim2_step(void **state)
{
    (void)state;
    TIM_TypeDef t;
    memset(&t, 0, sizeof t);
    assert_int_equal(hc_tim_step_init(&t, 84000000u, 1000u), 0);
    assert_int_equal(t.PSC, 83u);  /* 84 MHz / 84 = 1 MHz */
    assert_int_equal(t.ARR, 999u); /* 1000 counts = 1 ms */
    assert_int_equal(t.DIER, 1u);
    assert_int_equal(t.EGR, 1u);
    hc_tim_start(&t);
    assert_int_equal(t.CR1 & 1u, 1u);
    assert_int_equal(hc_tim_isr_ack(&t), 0);
    t.SR = 1u;
    assert_int_equal(hc_tim_isr_ack(&t), 1);
    assert_int_equal(hc_tim_step_init(&t, 84500000u, 1000u), -EINVAL);
    assert_int_equal(hc_tim_step_init(&t, 84000000u, 0u), -EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_bit_timing_exact_rates, setup),
        cmocka_unit_test_setup(test_bit_timing_rejects_inexact, setup),
        cmocka_unit_test_setup(test_init_registers, setup),
        cmocka_unit_test_setup(test_init_loopback, setup),
        cmocka_unit_test_setup(test_init_times_out_instead_of_hanging, setup),
        cmocka_unit_test_setup(test_init_rejects_bad_config, setup),
        cmocka_unit_test_setup(test_send_mailboxes, setup),
        cmocka_unit_test_setup(test_rx_into_ring, setup),
        cmocka_unit_test_setup(test_rx_ring_full_drops_and_counts, setup),
        cmocka_unit_test_setup(test_fifo_overrun_and_bus_off_counted, setup),
        cmocka_unit_test_setup(test_tim2_step, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
