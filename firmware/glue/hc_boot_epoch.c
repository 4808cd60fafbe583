/* hc_boot_epoch.c: the boot epoch decision (see hc_boot_epoch.h). */
#include "hc_boot_epoch.h"

#include <errno.h>
#include <stddef.h>

static const uint8_t magic[4] = {'H', 'C', 'B', 'E'};

uint32_t hc_boot_epoch_crc32(const uint8_t *p, unsigned n)
{
    uint32_t c = 0xFFFFFFFFu;
    for (unsigned i = 0; i < n; ++i) {
        c ^= p[i];
        for (int b = 0; b < 8; ++b)
            c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
    }
    return c ^ 0xFFFFFFFFu;
}

static void put_le32(uint8_t *p, uint32_t v)
{
    for (int i = 0; i < 4; ++i)
        p[i] = (uint8_t)(v >> (8 * i));
}

static uint32_t get_le32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

void hc_boot_epoch_encode(uint32_t epoch, uint8_t rec[HC_BOOT_EPOCH_REC_LEN])
{
    for (int i = 0; i < 4; ++i)
        rec[i] = magic[i];
    put_le32(rec + 4, epoch);
    put_le32(rec + 8, hc_boot_epoch_crc32(rec, 8));
}

static int all_bytes(const uint8_t *rec, uint8_t v)
{
    for (unsigned i = 0; i < HC_BOOT_EPOCH_REC_LEN; ++i)
        if (rec[i] != v)
            return 0;
    return 1;
}

int hc_boot_epoch_decode(const uint8_t rec[HC_BOOT_EPOCH_REC_LEN], uint32_t *epoch)
{
    if (all_bytes(rec, 0x00u) || all_bytes(rec, 0xFFu))
        return HC_BOOT_EPOCH_BLANK;
    for (int i = 0; i < 4; ++i)
        if (rec[i] != magic[i])
            return HC_BOOT_EPOCH_CORRUPT;
    const uint32_t e = get_le32(rec + 4);
    if (get_le32(rec + 8) != hc_boot_epoch_crc32(rec, 8) || e == 0 || e == HC_BOOT_EPOCH_NONE)
        return HC_BOOT_EPOCH_CORRUPT;
    if (epoch)
        *epoch = e;
    return HC_BOOT_EPOCH_VALID;
}

int hc_boot_epoch_start(const uint8_t slot0[HC_BOOT_EPOCH_REC_LEN],
                        const uint8_t slot1[HC_BOOT_EPOCH_REC_LEN],
                        hc_boot_epoch_start_result *r)
{
    if (r == NULL)
        return -EINVAL;
    r->epoch = HC_BOOT_EPOCH_NONE;
    r->status = HC_BOOT_EPOCH_OK;
    r->write_slot = 0;
    if (slot0 == NULL || slot1 == NULL)
        return -EINVAL;
    uint32_t e[2] = {0, 0};
    const int s[2] = {hc_boot_epoch_decode(slot0, &e[0]), hc_boot_epoch_decode(slot1, &e[1])};
    const int corrupt = s[0] == HC_BOOT_EPOCH_CORRUPT || s[1] == HC_BOOT_EPOCH_CORRUPT;
    uint64_t next;
    if (s[0] == HC_BOOT_EPOCH_VALID || s[1] == HC_BOOT_EPOCH_VALID) {
        const int newest = s[0] != HC_BOOT_EPOCH_VALID ||
                           (s[1] == HC_BOOT_EPOCH_VALID && e[1] > e[0]);
        r->write_slot = (uint8_t)(1 - newest);
        next = (uint64_t)e[newest] + 1u + (corrupt ? 1u : 0u);
    } else if (s[1] == HC_BOOT_EPOCH_BLANK) {   /* slot 0 blank, or a torn or damaged first write */
        next = corrupt ? 2u : 1u;
    } else {
        return -EBADMSG;
    }
    if (next >= HC_BOOT_EPOCH_NONE)
        return -ERANGE;
    r->epoch = (uint32_t)next;
    r->status = corrupt ? HC_BOOT_EPOCH_REPAIRED
                        : next == 1u ? HC_BOOT_EPOCH_FIRST : HC_BOOT_EPOCH_OK;
    hc_boot_epoch_encode(r->epoch, r->record);
    return 0;
}
