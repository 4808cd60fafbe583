/* bkpsram.h: the boot epoch store of the STM32F405 (firmware/glue/hc_boot_epoch.h) in the 4 KB
 * backup SRAM (RM0090 5.1.2): the two 12-byte slots as 2 x 3 words at the start of it.
 *
 * The backup SRAM keeps its contents over every reset and, with the backup regulator on (BRE),
 * on VBAT while VDD is off; it needs no erase and has no wear limit, so the epoch is written at
 * every start. What a power loss does:
 *  - during the write of a slot: each 32-bit store is whole, so the slot holds a mix of old
 *    and new words, its CRC fails, and the next start skips one epoch (hc_boot_epoch.h); the
 *    other slot is untouched. The epoch is used only after the slot reads back equal.
 *  - VDD and VBAT both lost (no battery): both slots read blank and the epoch starts at 1
 *    again, so frames recorded before can be accepted again. A board without a kept VBAT must
 *    store the epoch in a flash sector instead.
 */
#ifndef HC_STM32_BKPSRAM_H
#define HC_STM32_BKPSRAM_H

#include <stdint.h>

/* Backup domain access (PWREN, DBP, BKPSRAMEN) and the backup regulator (BRE; BRR polled up
 * to `timeout` iterations when wait_ready). 0 or -ETIMEDOUT. */
int hc_bkpsram_enable(uint8_t wait_ready, uint32_t timeout);

/* The epoch of this start from the store at `words` (6 words; BKPSRAM_BASE on the board, any
 * RAM in tests): read both slots, decide, write the chosen slot word by word, read it back.
 * Returns 0, or the decision's -EBADMSG / -ERANGE, or -EIO when the read-back differs; on
 * failure *epoch = HC_BOOT_EPOCH_NONE (every command is refused). */
int hc_bkpsram_epoch(volatile uint32_t *words, uint32_t *epoch);

#endif
