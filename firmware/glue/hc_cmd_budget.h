/* hc_cmd_budget.h: the verification budget of the authenticated operator commands (AUTOSAR
 * SecOC style: a truncated MAC is acceptable only when the verifier limits and reports failed
 * verifications). Portable C99, no allocation, caller-owned state, time passed in.
 *
 * Domains: one per command ID (index 0..HC_SECOC_N_IDS-1, as in hc_can_secoc.h) and one for all
 * IDs together (HC_CMD_BUDGET_ALL). Each failed verification (MAC mismatch or stale FV) of ID i
 * counts in domain i and in the all-IDs domain. Per domain:
 *   - a leaky bucket: `failures` grows by one per failure and forgets one per leak_ms;
 *   - when it reaches the domain's limit (max_failures_per_id, or max_failures_total for the
 *     all-IDs domain), the domain locks for L(level) = min(lockout_first_ms * 2^level,
 *     lockout_max_ms), level grows by one, and the bucket empties;
 *   - level returns to 0 only after level_reset_ms with no failure in the domain (lockouts
 *     included in that time); an accepted command changes nothing, so genuine traffic
 *     interleaved with an attack never buys the attacker tries.
 * While a domain is locked, frames of its IDs (all IDs, for the all-IDs domain) are dropped
 * unverified. The first lockout latches the security event (hc_cmd_budget.security_event); only
 * hc_cmd_budget_clear_event clears it (hc_app: an authenticated CLEAR_FAULT).
 *
 * Expected time to one accepted forgery with the defaults (firmware/glue/README.md derives it):
 * more than 15 years for an attacker sending at the full bus rate without pause.
 */
#ifndef HC_CMD_BUDGET_H
#define HC_CMD_BUDGET_H

#include <stdint.h>

#include "hc_can_secoc.h"

#define HC_CMD_BUDGET_ALL HC_SECOC_N_IDS              /* the all-IDs domain */
#define HC_CMD_BUDGET_N_DOMAINS (HC_SECOC_N_IDS + 1u)

typedef struct hc_cmd_budget_config {
    uint16_t max_failures_per_id; /* bucket size of each ID's domain; default 4 */
    uint16_t max_failures_total;  /* bucket size of the all-IDs domain; default 8 */
    uint32_t leak_ms;             /* one failure forgotten per leak_ms; default 60000 */
    uint32_t lockout_first_ms;    /* the first lockout of a domain; default 1000 */
    uint32_t lockout_max_ms;      /* doubling stops here; default 1024000 (17 min) */
    uint32_t level_reset_ms;      /* quiet time that resets the doubling; default 4096000 */
} hc_cmd_budget_config;

typedef struct hc_cmd_budget_domain {
    uint16_t failures;         /* in the bucket */
    uint8_t level;             /* the next lockout lasts L(level) */
    uint8_t have_failure;      /* last_failure_us is valid */
    uint64_t leak_ref_us;      /* the bucket's leak is accounted up to here */
    uint64_t last_failure_us;
    uint64_t locked_until_us;  /* locked while now < this */
} hc_cmd_budget_domain;

typedef struct hc_cmd_budget {
    hc_cmd_budget_config cfg;
    hc_cmd_budget_domain d[HC_CMD_BUDGET_N_DOMAINS];
    uint32_t lockouts;         /* lockouts started, all domains */
    uint8_t security_event;    /* latched at the first lockout */
} hc_cmd_budget;

void hc_cmd_budget_config_default(hc_cmd_budget_config *cfg);
/* 0, or -EINVAL (a zero limit or period, or lockout_max_ms < lockout_first_ms). */
int hc_cmd_budget_init(hc_cmd_budget *b, const hc_cmd_budget_config *cfg, uint64_t now_us);
/* 1 when a command of ID index idx (0..HC_SECOC_N_IDS-1) must be dropped unverified now (its
 * domain or the all-IDs domain locked), else 0. */
int hc_cmd_budget_locked(const hc_cmd_budget *b, unsigned idx, uint64_t now_us);
/* One failed verification of ID index idx at now_us; may start lockouts. */
void hc_cmd_budget_failure(hc_cmd_budget *b, unsigned idx, uint64_t now_us);
/* Bit i set: domain i locked now (bit HC_CMD_BUDGET_ALL: all IDs). */
uint8_t hc_cmd_budget_locked_mask(const hc_cmd_budget *b, uint64_t now_us);
void hc_cmd_budget_clear_event(hc_cmd_budget *b);
/* Latches the SECURITY event for an attack seen outside command verification (hc_app: a CMD_FV
 * report on the bus that this controller did not send). */
void hc_cmd_budget_latch_event(hc_cmd_budget *b);

#endif
