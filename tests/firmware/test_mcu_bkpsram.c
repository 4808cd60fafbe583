/* test_mcu_bkpsram.c: the STM32F405 boot epoch store (firmware/platform/stm32f4/bkpsram.h)
 * over a RAM array in place of the backup SRAM: the slot layout (two records of 3 words, bytes
 * little-endian in each word), alternation, a write cut after each word (a power loss between
 * two 32-bit stores) and a cleared store. */
#include <errno.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "bkpsram.h"
#include "hc_boot_epoch.h"

static void test_starts_alternate_slots(void **s)
{
    (void)s;
    volatile uint32_t w[6] = {0, 0, 0, 0, 0, 0};
    uint32_t e = 0;
    for (uint32_t k = 1; k <= 4; ++k) {
        assert_int_equal(0, hc_bkpsram_epoch(w, &e));
        assert_int_equal(k, e);
    }
    /* slot 0 holds epoch 3, slot 1 epoch 4: "HCBE" = 0x45424348 little-endian, then the epoch */
    assert_int_equal(0x45424348u, w[0]);
    assert_int_equal(3, w[1]);
    assert_int_equal(0x45424348u, w[3]);
    assert_int_equal(4, w[4]);
}

/* Power lost after 0, 1 or 2 of the 3 word stores of the next start's slot: the next start
 * is above every epoch used (4), never a reuse. */
static void test_cut_between_words(void **s)
{
    (void)s;
    for (unsigned cut = 0; cut < 3u; ++cut) {
        volatile uint32_t w[6] = {0, 0, 0, 0, 0, 0};
        uint32_t e = 0;
        for (int k = 0; k < 4; ++k)
            assert_int_equal(0, hc_bkpsram_epoch(w, &e));
        uint32_t saved[6];
        for (int i = 0; i < 6; ++i)
            saved[i] = w[i];
        assert_int_equal(0, hc_bkpsram_epoch(w, &e));   /* epoch 5 into slot 0 */
        assert_int_equal(5, e);
        for (unsigned i = cut; i < 3u; ++i)
            w[i] = saved[i];                            /* the words after the cut never landed */
        assert_int_equal(0, hc_bkpsram_epoch(w, &e));
        assert_true(e > 4);
    }
}

static void test_cleared_store_refused_or_first(void **s)
{
    (void)s;
    volatile uint32_t w[6] = {0, 0, 0, 0xdeadbeefu, 1, 2};   /* slot 0 blank, slot 1 garbage */
    uint32_t e = 0;
    assert_int_equal(-EBADMSG, hc_bkpsram_epoch(w, &e));
    assert_int_equal(HC_BOOT_EPOCH_NONE, e);
    assert_int_equal(0xdeadbeefu, w[3]);                      /* nothing written */
    for (int i = 0; i < 6; ++i)
        w[i] = 0xFFFFFFFFu;                                   /* blank as erased */
    assert_int_equal(0, hc_bkpsram_epoch(w, &e));
    assert_int_equal(1, e);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_starts_alternate_slots),
        cmocka_unit_test(test_cut_between_words),
        cmocka_unit_test(test_cleared_store_refused_or_first),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
