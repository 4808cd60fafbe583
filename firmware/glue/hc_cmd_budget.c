/* hc_cmd_budget.c: the verification budget of the authenticated commands (see hc_cmd_budget.h). */
#include "hc_cmd_budget.h"

#include <errno.h>
#include <stddef.h>

void hc_cmd_budget_config_default(hc_cmd_budget_config *cfg)
{
    cfg->max_failures_per_id = 4;
    cfg->max_failures_total = 8;
    cfg->leak_ms = 60000u;
    cfg->lockout_first_ms = 1000u;
    cfg->lockout_max_ms = 1024000u;
    cfg->level_reset_ms = 4096000u;
}

int hc_cmd_budget_init(hc_cmd_budget *b, const hc_cmd_budget_config *cfg, uint64_t now_us)
{
    if (b == NULL || cfg == NULL || cfg->max_failures_per_id == 0 || cfg->max_failures_total == 0 ||
        cfg->leak_ms == 0 || cfg->lockout_first_ms == 0 || cfg->level_reset_ms == 0 ||
        cfg->lockout_max_ms < cfg->lockout_first_ms)
        return -EINVAL;
    b->cfg = *cfg;
    for (unsigned i = 0; i < HC_CMD_BUDGET_N_DOMAINS; ++i) {
        hc_cmd_budget_domain *d = &b->d[i];
        d->failures = 0;
        d->level = 0;
        d->have_failure = 0;
        d->leak_ref_us = now_us;
        d->last_failure_us = now_us;
        d->locked_until_us = now_us;
    }
    b->lockouts = 0;
    b->security_event = 0;
    return 0;
}

static int domain_locked(const hc_cmd_budget_domain *d, uint64_t now_us)
{
    return now_us < d->locked_until_us;
}

int hc_cmd_budget_locked(const hc_cmd_budget *b, unsigned idx, uint64_t now_us)
{
    if (idx >= HC_SECOC_N_IDS)
        return 1;
    return domain_locked(&b->d[idx], now_us) || domain_locked(&b->d[HC_CMD_BUDGET_ALL], now_us);
}

/* L(level) in us: lockout_first_ms * 2^level, capped at lockout_max_ms. */
static uint64_t lockout_us(const hc_cmd_budget_config *cfg, uint8_t level)
{
    uint64_t ms = cfg->lockout_first_ms;
    for (uint8_t i = 0; i < level && ms < cfg->lockout_max_ms; ++i)
        ms *= 2u;
    if (ms > cfg->lockout_max_ms)
        ms = cfg->lockout_max_ms;
    return ms * 1000u;
}

static void domain_failure(hc_cmd_budget *b, hc_cmd_budget_domain *d, uint16_t limit, uint64_t now_us)
{
    const uint64_t leak_us = (uint64_t)b->cfg.leak_ms * 1000u;
    if (d->have_failure && now_us - d->last_failure_us >= (uint64_t)b->cfg.level_reset_ms * 1000u)
        d->level = 0;
    /* the leak since the last accounting (none while empty: no credit is saved up) */
    if (d->failures == 0 || now_us < d->leak_ref_us) {
        d->leak_ref_us = now_us > d->leak_ref_us ? now_us : d->leak_ref_us;
    } else {
        const uint64_t n = (now_us - d->leak_ref_us) / leak_us;
        d->failures = n >= d->failures ? 0 : (uint16_t)(d->failures - n);
        d->leak_ref_us = d->failures == 0 ? now_us : d->leak_ref_us + n * leak_us;
    }
    d->failures++;
    d->have_failure = 1;
    d->last_failure_us = now_us;
    if (d->failures >= limit) {
        d->locked_until_us = now_us + lockout_us(&b->cfg, d->level);
        if (d->level < 255u)
            d->level++;
        d->failures = 0;
        d->leak_ref_us = d->locked_until_us;
        b->lockouts++;
        b->security_event = 1;
    }
}

void hc_cmd_budget_failure(hc_cmd_budget *b, unsigned idx, uint64_t now_us)
{
    if (idx >= HC_SECOC_N_IDS)
        return;
    domain_failure(b, &b->d[idx], b->cfg.max_failures_per_id, now_us);
    domain_failure(b, &b->d[HC_CMD_BUDGET_ALL], b->cfg.max_failures_total, now_us);
}

uint8_t hc_cmd_budget_locked_mask(const hc_cmd_budget *b, uint64_t now_us)
{
    uint8_t m = 0;
    for (unsigned i = 0; i < HC_CMD_BUDGET_N_DOMAINS; ++i)
        if (domain_locked(&b->d[i], now_us))
            m = (uint8_t)(m | (1u << i));
    return m;
}

void hc_cmd_budget_clear_event(hc_cmd_budget *b)
{
    b->security_event = 0;
}

void hc_cmd_budget_latch_event(hc_cmd_budget *b)
{
    b->security_event = 1;
}
