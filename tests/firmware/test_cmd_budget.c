/* test_cmd_budget.c: the verification budget of the authenticated commands
 * (firmware/glue/hc_cmd_budget.h): the lockout schedule driven step by step, and attackers at
 * the full bus rate whose failed verifications per second are compared with the bound that
 * firmware/glue/README.md derives (and from which it states the expected time to forgery). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "hc_cmd_budget.h"

#define S_US 1000000ull

/* The README's bound on failed verifications per second with the defaults:
 * K_all * max over N of (N + 1) / (sum_{n<N} L(n) + max(Q, L(N))) + 1 / leak, with
 * K_all = 8, L(n) = min(2^n, 1024) s, Q = 4096 s, leak = 60 s: the maximum is at N = 9,
 * 10 / (511 + 4096) = 0.0021706 lockouts/s, so 8 * 0.0021706 + 1/60 = 0.034032 /s. */
#define BOUND_PER_S 0.034032

static hc_cmd_budget fresh(uint64_t now_us)
{
    hc_cmd_budget b;
    hc_cmd_budget_config c;
    hc_cmd_budget_config_default(&c);
    assert_int_equal(hc_cmd_budget_init(&b, &c, now_us), 0);
    return b;
}

static int all_locked(const hc_cmd_budget *b, uint64_t t)
{
    for (unsigned i = 0; i < HC_SECOC_N_IDS; ++i)
        if (!hc_cmd_budget_locked(b, i, t))
            return 0;
    return 1;
}

/* 8 failures spread over the IDs (none reaches its own 4) lock every ID for 1 s, then 2, 4, ...,
 * 1024 s, and 1024 s from then on; the first lockout latches the SECURITY event. */
static void doubling_schedule(void **state)
{
    (void)state;
    uint64_t t = 10 * S_US;
    hc_cmd_budget b = fresh(t);
    for (int k = 0; k < 13; ++k) {
        for (unsigned i = 0; i < 8; ++i) {
            assert_false(all_locked(&b, t));
            hc_cmd_budget_failure(&b, i % HC_SECOC_N_IDS, t);
            t += 227;   /* one frame time at the full bus rate */
        }
        t -= 227;
        const uint64_t expect_s = k <= 10 ? (1ull << k) : 1024ull;
        assert_true(all_locked(&b, t));
        assert_true(hc_cmd_budget_locked_mask(&b, t) & (1u << HC_CMD_BUDGET_ALL));
        assert_true(all_locked(&b, t + expect_s * S_US - 1));
        assert_false(all_locked(&b, t + expect_s * S_US));
        assert_int_equal(b.d[HC_CMD_BUDGET_ALL].level, k + 1);
        assert_int_equal(b.security_event, 1);
        t += expect_s * S_US;
    }
    hc_cmd_budget_clear_event(&b);
    assert_int_equal(b.security_event, 0);
}

/* 4 failures of one ID lock that ID only; the others stay open. */
static void per_id_lockout(void **state)
{
    (void)state;
    uint64_t t = 5 * S_US;
    hc_cmd_budget b = fresh(t);
    for (int i = 0; i < 3; ++i)
        hc_cmd_budget_failure(&b, 4, t++);
    assert_false(hc_cmd_budget_locked(&b, 4, t));
    assert_int_equal(b.security_event, 0);
    hc_cmd_budget_failure(&b, 4, t);
    assert_true(hc_cmd_budget_locked(&b, 4, t));
    for (unsigned i = 0; i < 4; ++i)
        assert_false(hc_cmd_budget_locked(&b, i, t));
    assert_int_equal(hc_cmd_budget_locked_mask(&b, t), 1u << 4);
    assert_false(hc_cmd_budget_locked(&b, 4, t + S_US));
    assert_int_equal(b.security_event, 1);
    assert_true(hc_cmd_budget_locked(&b, HC_SECOC_N_IDS, t));   /* no such ID: always refused */
}

/* The bucket forgets one failure per 60 s and saves no credit while empty. */
static void leak(void **state)
{
    (void)state;
    uint64_t t = 0;
    hc_cmd_budget b = fresh(t);
    for (unsigned i = 0; i < 7; ++i)
        hc_cmd_budget_failure(&b, i % HC_SECOC_N_IDS, t);
    t += 60 * S_US;   /* 7 - 1 = 6 */
    hc_cmd_budget_failure(&b, 0, t);
    assert_false(all_locked(&b, t));   /* 7 */
    hc_cmd_budget_failure(&b, 1, t);
    assert_true(all_locked(&b, t));    /* 8 */

    b = fresh(0);
    t = 3600 * S_US;   /* an hour of quiet saves nothing */
    for (unsigned i = 0; i < 7; ++i)
        hc_cmd_budget_failure(&b, i % HC_SECOC_N_IDS, t);
    assert_false(all_locked(&b, t));
    hc_cmd_budget_failure(&b, 2, t);
    assert_true(all_locked(&b, t));
}

/* The doubling returns to 1 s only after 4096 s without a failure. */
static void level_reset(void **state)
{
    (void)state;
    uint64_t t = 0;
    hc_cmd_budget b = fresh(t);
    for (int k = 0; k < 4; ++k) {   /* lockouts of 1, 2, 4, 8 s */
        for (unsigned i = 0; i < 8; ++i)
            hc_cmd_budget_failure(&b, i % HC_SECOC_N_IDS, t);
        t += (1ull << k) * S_US;
    }
    t += 4000 * S_US;   /* 4008 s since the last failure: not yet */
    for (unsigned i = 0; i < 8; ++i)
        hc_cmd_budget_failure(&b, i % HC_SECOC_N_IDS, t);
    assert_true(all_locked(&b, t + 15 * S_US));   /* 16 s */
    t += 16 * S_US + 4096 * S_US;
    for (unsigned i = 0; i < 8; ++i)
        hc_cmd_budget_failure(&b, i % HC_SECOC_N_IDS, t);
    assert_true(all_locked(&b, t + S_US - 1));
    assert_false(all_locked(&b, t + S_US));      /* back to 1 s */
}

static void bad_config(void **state)
{
    (void)state;
    hc_cmd_budget b;
    hc_cmd_budget_config c;
    hc_cmd_budget_config_default(&c);
    c.lockout_max_ms = 10;
    assert_int_equal(hc_cmd_budget_init(&b, &c, 0), -22);
    hc_cmd_budget_config_default(&c);
    c.max_failures_total = 0;
    assert_int_equal(hc_cmd_budget_init(&b, &c, 0), -22);
    assert_int_equal(hc_cmd_budget_init(NULL, &c, 0), -22);
}

/* An attacker at the full bus rate (one frame per 227 us, IDs in turn) for `days`: it sends
 * whenever its next ID is open. After `cycle` lockouts (0: never) it pauses until the doubling
 * resets. Returns failed verifications per second. */
static double attack(double days, int cycle)
{
    uint64_t t = 0;
    const uint64_t end = (uint64_t)(days * 86400.0) * S_US;
    hc_cmd_budget b = fresh(t);
    unsigned id = 0;
    uint64_t fails = 0, last_fail = 0;
    uint32_t lockouts_in_cycle = 0, seen = 0;
    while (t < end) {
        if (cycle > 0 && lockouts_in_cycle >= (uint32_t)cycle) {
            t = last_fail + 4096ull * S_US;
            lockouts_in_cycle = 0;
            continue;
        }
        if (b.d[HC_CMD_BUDGET_ALL].locked_until_us > t) {
            t = b.d[HC_CMD_BUDGET_ALL].locked_until_us;
            continue;
        }
        unsigned tries = 0;   /* the next ID not locked on its own */
        while (tries < HC_SECOC_N_IDS && hc_cmd_budget_locked(&b, id, t)) {
            id = (id + 1) % HC_SECOC_N_IDS;
            ++tries;
        }
        if (tries == HC_SECOC_N_IDS) {
            t += 227;
            continue;
        }
        hc_cmd_budget_failure(&b, id, t);
        fails++;
        last_fail = t;
        if (b.lockouts != seen) {
            lockouts_in_cycle += b.lockouts - seen;
            seen = b.lockouts;
        }
        id = (id + 1) % HC_SECOC_N_IDS;
        t += 227;
    }
    return (double)fails / (days * 86400.0);
}

/* A slow drip: one failure per half leak period, forever. */
static double drip(double days)
{
    hc_cmd_budget b = fresh(0);
    uint64_t fails = 0;
    for (uint64_t t = 0; t < (uint64_t)(days * 86400.0) * S_US; t += 60 * S_US / 2) {
        if (all_locked(&b, t))
            continue;
        hc_cmd_budget_failure(&b, (unsigned)(fails % HC_SECOC_N_IDS), t);
        fails++;
    }
    return (double)fails / (days * 86400.0);
}

static void attackers_within_bound(void **state)
{
    (void)state;
    double worst = 0.0;
    const double r0 = attack(60.0, 0);
    print_message("continuous attacker: %.6f failed verifications/s\n", r0);
    worst = fmax(worst, r0);
    for (int n = 1; n <= 13; ++n) {
        const double r = attack(60.0, n);
        print_message("attacker pausing for the reset after %d lockouts: %.6f /s\n", n, r);
        worst = fmax(worst, r);
    }
    const double rd = drip(60.0);
    print_message("drip attacker (one per 30 s): %.6f /s\n", rd);
    worst = fmax(worst, rd);
    assert_true(worst <= BOUND_PER_S);
    /* the continuous attacker ends at 8 per 1024 s */
    assert_true(fabs(r0 - 8.0 / 1024.0) < 0.0005);
    /* expected time to one accepted forgery at the bound: 2^24 tries, in years */
    const double years = 16777216.0 / BOUND_PER_S / (365.25 * 86400.0);
    print_message("expected time to forgery at the bound: %.1f years (worst attacker here %.1f)\n",
                  years, 16777216.0 / worst / (365.25 * 86400.0));
    assert_true(years > 10.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(doubling_schedule), cmocka_unit_test(per_id_lockout),
        cmocka_unit_test(leak),              cmocka_unit_test(level_reset),
        cmocka_unit_test(bad_config),        cmocka_unit_test(attackers_within_bound),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
