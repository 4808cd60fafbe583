/* bkpsram.c: the boot epoch in the backup SRAM (see bkpsram.h). */
#include "bkpsram.h"

#include <errno.h>

#include "hc_boot_epoch.h"
#include "stm32f4_regs.h"

#define SLOT_WORDS (HC_BOOT_EPOCH_REC_LEN / 4u)

int hc_bkpsram_enable(uint8_t wait_ready, uint32_t timeout)
{
    RCC->APB1ENR |= RCC_APB1ENR_PWREN;
    PWR->CR |= PWR_CR_DBP;
    RCC->AHB1ENR |= RCC_AHB1ENR_BKPSRAMEN;
    PWR->CSR |= PWR_CSR_BRE;
    if (!wait_ready)
        return 0;
    for (uint32_t i = 0; i < timeout; ++i)
        if (PWR->CSR & PWR_CSR_BRR)
            return 0;
    return -ETIMEDOUT;
}

static void load(volatile const uint32_t *w, uint8_t rec[HC_BOOT_EPOCH_REC_LEN])
{
    for (unsigned i = 0; i < SLOT_WORDS; ++i) {
        const uint32_t v = w[i];
        for (unsigned b = 0; b < 4u; ++b)
            rec[4u * i + b] = (uint8_t)(v >> (8u * b));
    }
}

static uint32_t word_of(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

int hc_bkpsram_epoch(volatile uint32_t *words, uint32_t *epoch)
{
    uint8_t s0[HC_BOOT_EPOCH_REC_LEN], s1[HC_BOOT_EPOCH_REC_LEN];
    hc_boot_epoch_start_result r;
    *epoch = HC_BOOT_EPOCH_NONE;
    load(words, s0);
    load(words + SLOT_WORDS, s1);
    const int rc = hc_boot_epoch_start(s0, s1, &r);
    if (rc < 0)
        return rc;
    volatile uint32_t *dst = words + SLOT_WORDS * r.write_slot;
    for (unsigned i = 0; i < SLOT_WORDS; ++i)
        dst[i] = word_of(r.record + 4u * i);
    /* the read-back of the same addresses completes after the writes (same bus, same slave) */
    for (unsigned i = 0; i < SLOT_WORDS; ++i)
        if (dst[i] != word_of(r.record + 4u * i))
            return -EIO;
    *epoch = r.epoch;
    return 0;
}
