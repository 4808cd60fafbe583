/* fw_rt_stats.h: fixed-memory timing statistics of fw-linux's realtime loop (no allocation
 * in the loop, no stored samples): a histogram of 1 us bins up to FW_RT_HIST_US, the exact
 * maximum and the count. Percentiles by nearest rank (the p-th of n sorted samples is sample
 * ceil(p n / 100)), reported as the upper edge of that sample's bin, so the true value is at
 * most the figure and at least the figure - 1 us; a percentile that falls in the overflow bin
 * (>= FW_RT_HIST_US) is the exact maximum. Header-only (static inline): fw_linux.c and its
 * unit test include it. */
#ifndef FW_RT_STATS_H
#define FW_RT_STATS_H

#include <stdint.h>

#define FW_RT_HIST_US 20000

typedef struct fw_rt_hist {
    uint32_t bins[FW_RT_HIST_US + 1];   /* [i] counts samples in [i, i + 1) us; last: overflow */
    uint64_t n;
    int64_t max_ns;
} fw_rt_hist;

static inline void fw_rt_hist_reset(fw_rt_hist *h)
{
    for (int i = 0; i <= FW_RT_HIST_US; ++i)
        h->bins[i] = 0;
    h->n = 0;
    h->max_ns = 0;
}

/* ns < 0 counts as 0 (a clock that went backwards by less than a bin is noise). */
static inline void fw_rt_hist_add(fw_rt_hist *h, int64_t ns)
{
    if (ns < 0)
        ns = 0;
    const int64_t us = ns / 1000;
    h->bins[us < FW_RT_HIST_US ? us : FW_RT_HIST_US]++;
    if (h->n == 0 || ns > h->max_ns)
        h->max_ns = ns;
    h->n++;
}

/* p in (0, 100]; 0 when there are no samples. */
static inline double fw_rt_hist_pct_us(const fw_rt_hist *h, unsigned p)
{
    if (h->n == 0)
        return 0.0;
    uint64_t rank = (p * h->n + 99u) / 100u;   /* ceil(p n / 100), 1-based */
    if (rank < 1)
        rank = 1;
    uint64_t seen = 0;
    for (int i = 0; i < FW_RT_HIST_US; ++i) {
        seen += h->bins[i];
        if (seen >= rank) {
            const double edge = (double)(i + 1);
            const double max_us = (double)h->max_ns * 1e-3;
            return edge < max_us ? edge : max_us;   /* never above the exact maximum */
        }
    }
    return (double)h->max_ns * 1e-3;
}

#endif
