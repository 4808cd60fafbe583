/* test_boot_epoch.c: the boot epoch decision (firmware/glue/hc_boot_epoch.h). Independent
 * truths: the CRC-32 check value of "123456789" (0xCBF43926) and a record whose CRC comes from
 * Python's zlib.crc32; then properties over simulated stores: every start gives an epoch above
 * every epoch used before, whatever byte a write was torn at, whatever single bit of a stored
 * record flips; a store with no valid record that our writes cannot leave is refused. */
#include <errno.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "hc_boot_epoch.h"

#define L HC_BOOT_EPOCH_REC_LEN

/* A simulated store: two slots and the largest epoch ever made durable (used). */
typedef struct store {
    uint8_t slot[2][L];
    uint32_t max_used;
} store;

/* One start: decide, write the whole record (durable), use the epoch. */
static uint32_t boot(store *st)
{
    hc_boot_epoch_start_result r;
    assert_int_equal(0, hc_boot_epoch_start(st->slot[0], st->slot[1], &r));
    assert_true(r.epoch > st->max_used);
    memcpy(st->slot[r.write_slot], r.record, L);
    st->max_used = r.epoch;
    return r.epoch;
}

static void test_crc32_check_value(void **s)
{
    (void)s;
    assert_int_equal(0xCBF43926u, hc_boot_epoch_crc32((const uint8_t *)"123456789", 9));
}

static void test_record_bytes(void **s)
{
    (void)s;
    /* "HCBE", epoch 1 LE, zlib.crc32(b'HCBE\x01\x00\x00\x00') = 0x808672ee LE */
    static const uint8_t want[L] = {'H', 'C', 'B', 'E', 1, 0, 0, 0, 0xee, 0x72, 0x86, 0x80};
    uint8_t rec[L];
    uint32_t e = 0;
    hc_boot_epoch_encode(1, rec);
    assert_memory_equal(want, rec, L);
    assert_int_equal(HC_BOOT_EPOCH_VALID, hc_boot_epoch_decode(rec, &e));
    assert_int_equal(1, e);
    /* 42: zlib.crc32(b'HCBE\x2a\x00\x00\x00') = 0xf7b55ad1 */
    hc_boot_epoch_encode(42, rec);
    assert_int_equal(0xd1, rec[8]);
    assert_int_equal(0xf7, rec[11]);
    memset(rec, 0, L);
    assert_int_equal(HC_BOOT_EPOCH_BLANK, hc_boot_epoch_decode(rec, NULL));
    memset(rec, 0xFF, L);
    assert_int_equal(HC_BOOT_EPOCH_BLANK, hc_boot_epoch_decode(rec, NULL));
    rec[3] = 0;
    assert_int_equal(HC_BOOT_EPOCH_CORRUPT, hc_boot_epoch_decode(rec, NULL));
}

static void test_first_start_and_alternation(void **s)
{
    (void)s;
    store st;
    memset(&st, 0, sizeof st);
    hc_boot_epoch_start_result r;
    assert_int_equal(0, hc_boot_epoch_start(st.slot[0], st.slot[1], &r));
    assert_int_equal(HC_BOOT_EPOCH_FIRST, r.status);
    assert_int_equal(1, r.epoch);
    assert_int_equal(0, r.write_slot);
    /* erased flash (0xFF) is blank too */
    memset(&st, 0xFF, sizeof st.slot);
    st.max_used = 0;
    for (uint32_t k = 1; k <= 10; ++k) {
        assert_int_equal(0, hc_boot_epoch_start(st.slot[0], st.slot[1], &r));
        assert_int_equal(k == 1 ? HC_BOOT_EPOCH_FIRST : HC_BOOT_EPOCH_OK, r.status);
        assert_int_equal((k - 1) % 2, r.write_slot);   /* 0, 1, 0, 1, ... */
        assert_int_equal(k, boot(&st));
    }
}

/* A write torn after n of its bytes (the rest keeps the old bytes, or takes garbage), at every
 * n, after every number of clean boots 0..4: the next start is above every used epoch, and the
 * starts after it go on without reusing one. */
static void test_torn_write_every_byte(void **s)
{
    (void)s;
    for (int clean = 0; clean <= 4; ++clean)
        for (unsigned n = 0; n <= L; ++n)
            for (int garbage = 0; garbage < 2; ++garbage) {
                store st;
                memset(&st, 0, sizeof st);
                for (int i = 0; i < clean; ++i)
                    boot(&st);
                hc_boot_epoch_start_result r;
                assert_int_equal(0, hc_boot_epoch_start(st.slot[0], st.slot[1], &r));
                uint8_t *dst = st.slot[r.write_slot];
                for (unsigned i = 0; i < L; ++i)
                    if (i < n)
                        dst[i] = r.record[i];
                    else if (garbage)
                        dst[i] = (uint8_t)(0x5A ^ (i * 37u));
                /* the torn epoch was never used: max_used unchanged */
                for (int i = 0; i < 3; ++i)
                    boot(&st);
            }
}

/* Every single bit flip in either stored slot after 1..4 boots: refused or above every used
 * epoch, never a reuse. */
static void test_bit_flip_never_reuses(void **s)
{
    (void)s;
    for (int boots = 1; boots <= 4; ++boots)
        for (int slot = 0; slot < 2; ++slot)
            for (unsigned bit = 0; bit < 8 * L; ++bit) {
                store st;
                memset(&st, 0, sizeof st);
                for (int i = 0; i < boots; ++i)
                    boot(&st);
                st.slot[slot][bit / 8] ^= (uint8_t)(1u << (bit % 8));
                hc_boot_epoch_start_result r;
                const int rc = hc_boot_epoch_start(st.slot[0], st.slot[1], &r);
                if (rc < 0) {   /* only the states our writes cannot leave */
                    assert_int_equal(-EBADMSG, rc);
                    assert_int_equal(HC_BOOT_EPOCH_NONE, r.epoch);
                    continue;
                }
                assert_true(r.epoch > st.max_used);
            }
}

static void test_refused_states(void **s)
{
    (void)s;
    uint8_t blank[L], bad[L], valid[L];
    memset(blank, 0, L);
    hc_boot_epoch_encode(7, bad);
    bad[5] ^= 1;   /* CRC no longer matches */
    hc_boot_epoch_encode(7, valid);
    hc_boot_epoch_start_result r;
    assert_int_equal(-EBADMSG, hc_boot_epoch_start(bad, bad, &r));
    assert_int_equal(HC_BOOT_EPOCH_NONE, r.epoch);
    assert_int_equal(-EBADMSG, hc_boot_epoch_start(blank, bad, &r));
    assert_int_equal(HC_BOOT_EPOCH_NONE, r.epoch);
    /* corrupt first slot, blank second: a torn or damaged first write, epoch 1 skipped */
    assert_int_equal(0, hc_boot_epoch_start(bad, blank, &r));
    assert_int_equal(HC_BOOT_EPOCH_REPAIRED, r.status);
    assert_int_equal(2, r.epoch);
    assert_int_equal(0, r.write_slot);
    /* valid and corrupt: one epoch skipped, the corrupt slot rewritten */
    assert_int_equal(0, hc_boot_epoch_start(bad, valid, &r));
    assert_int_equal(HC_BOOT_EPOCH_REPAIRED, r.status);
    assert_int_equal(9, r.epoch);
    assert_int_equal(0, r.write_slot);
    /* epoch 0 and 0xFFFFFFFF are never valid records */
    uint8_t zero[L];
    hc_boot_epoch_encode(0, zero);
    assert_int_equal(HC_BOOT_EPOCH_CORRUPT, hc_boot_epoch_decode(zero, NULL));
    assert_int_equal(-EINVAL, hc_boot_epoch_start(NULL, blank, &r));
    assert_int_equal(-EINVAL, hc_boot_epoch_start(blank, blank, NULL));
}

static void test_exhausted(void **s)
{
    (void)s;
    uint8_t a[L], b[L];
    hc_boot_epoch_start_result r;
    hc_boot_epoch_encode(0xFFFFFFFDu, a);
    memset(b, 0, L);
    assert_int_equal(0, hc_boot_epoch_start(a, b, &r));
    assert_int_equal(0xFFFFFFFEu, r.epoch);   /* the last epoch */
    memcpy(b, r.record, L);
    assert_int_equal(-ERANGE, hc_boot_epoch_start(a, b, &r));
    assert_int_equal(HC_BOOT_EPOCH_NONE, r.epoch);
    /* a corrupt slot beside the last-but-one epoch: the skip runs out too */
    memset(b, 0x11, L);
    assert_int_equal(-ERANGE, hc_boot_epoch_start(a, b, &r));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_crc32_check_value),
        cmocka_unit_test(test_record_bytes),
        cmocka_unit_test(test_first_start_and_alternation),
        cmocka_unit_test(test_torn_write_every_byte),
        cmocka_unit_test(test_bit_flip_never_reuses),
        cmocka_unit_test(test_refused_states),
        cmocka_unit_test(test_exhausted),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
