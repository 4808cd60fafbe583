/* st_epoch.c: the boot epoch store (bkpsram.h, its decision in firmware/glue/hc_boot_epoch.h)
 * run by the self-test on the target CPU and on the host: successive starts, a record damaged
 * in either slot, and a store whose last epoch cannot be known. The store is a RAM array here:
 * QEMU's netduinoplus2 does not model the backup SRAM, and the decision and the word-by-word
 * write are the same code at either address. */
#include <errno.h>
#include <stdint.h>

#include "bkpsram.h"
#include "hc_boot_epoch.h"
#include "selftest_internal.h"

#define STORE_WORDS 6u

static void clear(volatile uint32_t *w, uint32_t value)
{
    for (unsigned i = 0; i < STORE_WORDS; ++i) {
        w[i] = value;
    }
}

void hc_selftest_epoch_store(void)
{
    static volatile uint32_t w[STORE_WORDS];
    uint32_t e = 0, ok = 1;
    clear(w, 0u);   /* blank: a cleared backup SRAM */
    for (uint32_t k = 1; k <= 4; ++k) {
        ok = ok && hc_bkpsram_epoch(w, &e) == 0 && e == k;
    }
    st_check("epoch.starts_count_up", ok, "blank store: starts 1..4 did not return 1..4");
    /* slot 0 holds 3, slot 1 holds 4 (written alternately). Slot 1 damaged: it may have held
     * 4 (a later damage) or never been written (a torn write), so the next is the valid 3 + 2 */
    w[4] ^= 1u;
    st_check("epoch.damaged_slot_skips_one", hc_bkpsram_epoch(w, &e) == 0 && e == 5 && w[4] == 5u,
             "a damaged slot beside epoch 3 did not give 5 into that slot");
    /* slot 0 (3) damaged beside slot 1 (5): 5 + 2 into slot 0 */
    w[1] ^= 0x100u;
    st_check("epoch.damaged_other_slot", hc_bkpsram_epoch(w, &e) == 0 && e == 7 && w[1] == 7u,
             "a damaged slot beside epoch 5 did not give 7 into that slot");
    /* both slots damaged: the last epoch is unknown, nothing is written, every command refused */
    w[1] ^= 0x2u;
    w[4] ^= 0x2u;
    const uint32_t before = w[4];
    st_check("epoch.unknown_refused",
             hc_bkpsram_epoch(w, &e) == -EBADMSG && e == HC_BOOT_EPOCH_NONE && w[4] == before,
             "two damaged slots were not refused with nothing written");
}
