/* hc_boot_epoch.h: the controller's boot epoch, a counter kept in non-volatile memory that
 * grows by one at every start, so that a command signed in an earlier boot is refused after a
 * restart (the epoch is part of every command MAC, can/proto/hc_can_secoc.h). This file is the
 * decision only: portable C99, no I/O. The platform reads the store's two records (slots), calls
 * hc_boot_epoch_start(), writes the one record it names, makes it durable, and only then passes
 * the epoch to hc_app (hc_app_config.boot_epoch).
 *
 * Record (HC_BOOT_EPOCH_REC_LEN = 12 bytes, little-endian):
 *     bytes 0..3  magic "HCBE"
 *     bytes 4..7  epoch, 1..0xFFFFFFFE
 *     bytes 8..11 CRC-32 (IEEE 802.3, reflected, init and xorout 0xFFFFFFFF) of bytes 0..7
 * A slot is blank (every byte 0x00, or every byte 0xFF: erased flash, cleared backup SRAM, an
 * empty file), valid (magic, CRC and range right) or corrupt (anything else).
 *
 * Two slots, written alternately: the new epoch goes into the slot that does NOT hold the
 * newest valid record, so a write torn by a power loss or crash damages only the record being
 * written. The epoch is used only after its write is durable.
 *
 * A corrupt slot is either a torn write (its epoch never used) or a record damaged later (its
 * epoch possibly used). The two cannot be told apart, so a corrupt slot skips one epoch: the
 * result is above every epoch that slot can have held, and no epoch is ever used twice.
 *
 * Decision (slot contents -> result):
 *   blank, blank              first start: epoch 1 into slot 0              HC_BOOT_EPOCH_FIRST
 *   corrupt, blank            the first write was torn, or its record damaged: epoch 2 into
 *                             slot 0                                        HC_BOOT_EPOCH_REPAIRED
 *   valid e, valid e'         max(e, e') + 1 into the older slot            HC_BOOT_EPOCH_OK
 *   valid e, blank            e + 1 into the blank slot                     HC_BOOT_EPOCH_OK
 *   valid e, corrupt          e + 2 into the corrupt slot                   HC_BOOT_EPOCH_REPAIRED
 *   the result above 0xFFFFFFFE  epochs exhausted: rekey, clear the store   -ERANGE
 *   blank, corrupt / corrupt, corrupt   no write of ours leaves this (slot 1 is written only
 *                             after slot 0): the store is damaged and the last epoch unknown
 *                                                                           -EBADMSG
 * (and the same with the slots swapped where the table is not about slot order.)
 * On -ERANGE and -EBADMSG nothing is written (the evidence stays) and the epoch is
 * HC_BOOT_EPOCH_NONE: hc_app then refuses every command of this boot. Recovery is explicit:
 * the operator clears the store (and, for -ERANGE, makes a new key, make key-new).
 * What the store itself cannot see: a store wiped whole (both slots blank again: a backup SRAM
 * that lost VBAT together with main power, a deleted file) starts at epoch 1 again, and frames
 * recorded before the wipe are fresh again until the epoch passes theirs.
 */
#ifndef HC_BOOT_EPOCH_H
#define HC_BOOT_EPOCH_H

#include <stdint.h>

#include "hc_can_msgs.h"

#define HC_BOOT_EPOCH_REC_LEN 12u
#define HC_BOOT_EPOCH_NONE HC_CMD_FV_NO_EPOCH   /* no trusted epoch: every command is refused */

enum hc_boot_epoch_slot_state {
    HC_BOOT_EPOCH_BLANK = 0,
    HC_BOOT_EPOCH_VALID = 1,
    HC_BOOT_EPOCH_CORRUPT = 2
};

enum hc_boot_epoch_status {
    HC_BOOT_EPOCH_FIRST = 0,     /* no epoch stored before (or only a torn first write) */
    HC_BOOT_EPOCH_OK = 1,        /* the next epoch after a valid record */
    HC_BOOT_EPOCH_REPAIRED = 2   /* a slot was corrupt: one epoch skipped, that slot rewritten */
};

typedef struct hc_boot_epoch_start_result {
    uint32_t epoch;               /* the epoch of this boot, or HC_BOOT_EPOCH_NONE */
    uint8_t status;               /* enum hc_boot_epoch_status, when 0 was returned */
    uint8_t write_slot;           /* 0 or 1: where `record` goes */
    uint8_t record[HC_BOOT_EPOCH_REC_LEN];
} hc_boot_epoch_start_result;

/* CRC-32 (IEEE) of n bytes. */
uint32_t hc_boot_epoch_crc32(const uint8_t *p, unsigned n);
/* The record of an epoch (1..0xFFFFFFFE). */
void hc_boot_epoch_encode(uint32_t epoch, uint8_t rec[HC_BOOT_EPOCH_REC_LEN]);
/* enum hc_boot_epoch_slot_state of a slot; *epoch (may be NULL) gets a valid record's epoch. */
int hc_boot_epoch_decode(const uint8_t rec[HC_BOOT_EPOCH_REC_LEN], uint32_t *epoch);
/* The decision above. 0 (r->status says which case; write r->record into r->write_slot and make
 * it durable before using r->epoch), -ERANGE or -EBADMSG (r->epoch = HC_BOOT_EPOCH_NONE, write
 * nothing), -EINVAL for NULL arguments. */
int hc_boot_epoch_start(const uint8_t slot0[HC_BOOT_EPOCH_REC_LEN],
                        const uint8_t slot1[HC_BOOT_EPOCH_REC_LEN],
                        hc_boot_epoch_start_result *r);

#endif
