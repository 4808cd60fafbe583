/* test_fw_rt_stats.c: fw-linux's fixed-memory timing histogram (firmware/platform/linux/
 * fw_rt_stats.h) against nearest-rank values worked out by hand: 1..100 us, a single sample,
 * the 1 % tail, the overflow bin, negative samples. */
#include "fw_test_util.h"

#include "fw_rt_stats.h"

static fw_rt_hist h;   /* 80 KiB: not on the stack */

static void test_one_to_hundred(void **state)
{
    (void)state;
    fw_rt_hist_reset(&h);
    for (int i = 100; i >= 1; --i)          /* 1.5, 2.5, ... 100.5 us: bin i */
        fw_rt_hist_add(&h, (int64_t)i * 1000 + 500);
    EXPECT_EQ(100, h.n);
    EXPECT_NEAR(51.0, fw_rt_hist_pct_us(&h, 50), 0);    /* 50th sample 50.5 us, bin [50, 51) */
    EXPECT_NEAR(100.0, fw_rt_hist_pct_us(&h, 99), 0);   /* 99th sample 99.5 us */
    EXPECT_NEAR(100.5, fw_rt_hist_pct_us(&h, 100), 1e-9); /* capped at the exact maximum */
    EXPECT_NEAR(100500, h.max_ns, 0);
}

static void test_tail_and_overflow(void **state)
{
    (void)state;
    fw_rt_hist_reset(&h);
    EXPECT_NEAR(0.0, fw_rt_hist_pct_us(&h, 50), 0);     /* no samples */
    fw_rt_hist_add(&h, 7200);
    EXPECT_NEAR(7.2, fw_rt_hist_pct_us(&h, 50), 1e-9);  /* one sample: min(edge 8, max 7.2) */
    fw_rt_hist_reset(&h);
    for (int i = 0; i < 990; ++i)
        fw_rt_hist_add(&h, 3000);
    for (int i = 0; i < 10; ++i)                         /* 1 %: beyond the histogram */
        fw_rt_hist_add(&h, (int64_t)50e6);
    EXPECT_NEAR(4.0, fw_rt_hist_pct_us(&h, 99), 0);     /* the 990th sample is still 3 us */
    fw_rt_hist_add(&h, (int64_t)60e6);                   /* now 11 of 1001 */
    EXPECT_NEAR(60000.0, fw_rt_hist_pct_us(&h, 99), 1e-9);  /* overflow bin: the maximum */
    EXPECT_NEAR(60000.0, fw_rt_hist_pct_us(&h, 100), 1e-9);
    fw_rt_hist_add(&h, -5);                              /* counted as 0 */
    EXPECT_EQ(1002, h.n);
    EXPECT_EQ(1, h.bins[0]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_one_to_hundred),
        cmocka_unit_test(test_tail_and_overflow),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
