/* hc_can_secoc.h: authenticated operator commands, AUTOSAR SecOC style: AES-128-CMAC
 * (RFC 4493) truncated to 24 bits, with a per-command-ID 32-bit freshness value (FV) whose low
 * 4 bits travel as the frame's sequence counter. Portable C99, no allocation; the key is passed
 * in by the caller and never stored outside the caller's hc_cmac_key, never printed.
 *
 * Authenticated data of a command frame (14 bytes):
 *     id & 0xff, id >> 8, data[1], data[2], data[3], data[4], FV (4 bytes, little-endian),
 *     boot epoch (4 bytes, little-endian)
 * i.e. the ID, the counter and the 28 payload bits (bits 8..39), the full FV and the
 * controller's boot epoch (firmware/glue/hc_boot_epoch.h): the freshness value is the pair
 * (epoch, FV), of which only the FV's low 4 bits travel. A frame signed in an earlier boot of
 * the controller carries another epoch, so its MAC fails (-EACCES) whatever its FV. The MAC is
 * the first 3 bytes of the CMAC, stored in bits 40..63 as data[5] = cmac[0], data[6] =
 * cmac[1], data[7] = cmac[2]. The CRC (byte 0) is computed last, over the MAC too.
 *
 * Receiver: the FV is rebuilt from the last accepted FV of that ID and the 4 received bits as
 * the smallest value > last with those low bits (at most 16 ahead); the MAC is checked with
 * it. A frame whose MAC matches an FV not newer than the last accepted one is a replay
 * (-ESTALE, recognised up to 16 values back); any other mismatch is -EACCES, including a sender
 * more than 16 values ahead (lost sync: the operator reads the last accepted FV from the
 * controller's CMD_FV report, hc_can_msgs.h, and continues at last_fv + 1).
 * Only a verified frame advances the FV.
 */
#ifndef HC_CAN_SECOC_H
#define HC_CAN_SECOC_H

#include <stddef.h>
#include <stdint.h>

#include "hc_can_msgs.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct hc_aes128 {
    uint8_t round_keys[176];
} hc_aes128;

/* FIPS-197 AES-128 block encryption. */
void hc_aes128_init(hc_aes128 *ctx, const uint8_t key[16]);
void hc_aes128_encrypt(const hc_aes128 *ctx, const uint8_t in[16], uint8_t out[16]);

typedef struct hc_cmac_key {
    hc_aes128 aes;
    uint8_t k1[16];
    uint8_t k2[16];
} hc_cmac_key;

/* RFC 4493 AES-CMAC: subkeys once, then any number of messages (n may be 0). */
void hc_cmac_init(hc_cmac_key *k, const uint8_t key[16]);
void hc_cmac(const hc_cmac_key *k, const uint8_t *msg, size_t n, uint8_t mac[16]);
/* Wipe the key material (volatile writes). */
void hc_cmac_wipe(hc_cmac_key *k);

#define HC_SECOC_N_IDS 5u   /* HC_CAN_ID_CMD_MODE .. HC_CAN_ID_CMD_FZ_D */

/* Sign a packed command frame for the controller boot `epoch` (learnt from its CMD_FV
 * report): requires f->id to be a command ID, fv >= 1 (the sender's freshness counter of that
 * ID starts at 1 in each epoch and grows by 1 per command) and (f->data[1] & 15) == (fv & 15);
 * writes the MAC and the CRC. Returns the frame length or -EINVAL. */
int hc_can_secoc_sign(const hc_cmac_key *k, uint32_t epoch, uint32_t fv, hc_can_frame *f);

typedef struct hc_can_secoc_rx {
    uint32_t epoch;                     /* this boot's epoch, part of every MAC; 0 after init */
    uint32_t last_fv[HC_SECOC_N_IDS];   /* last accepted FV per command ID; 0 = none yet */
    uint32_t accepted;
    uint32_t mac_failures;              /* -EACCES */
    uint32_t replays;                   /* -ESTALE */
} hc_can_secoc_rx;

/* Zero counters and FVs, the given boot epoch. */
void hc_can_secoc_rx_init(hc_can_secoc_rx *rx, uint32_t epoch);
/* Verify a command frame whose CRC/E2E check already passed. 0 = authentic and fresh (the FV
 * is advanced, *fv_out (may be NULL) gets it), -ENOMSG = not a command ID, -EACCES, -ESTALE,
 * -EINVAL. The frame is then unpacked with hc_can_unpack_cmd_*(). */
int hc_can_secoc_verify(const hc_cmac_key *k, hc_can_secoc_rx *rx, const hc_can_frame *f,
                        uint32_t *fv_out);

/* The controller's CMD_FV reports (resynchronisation, hc_can_msgs.h) are authenticated too:
 * AES-128-CMAC with the same key over [id & 0xff, id >> 8, data[1..5]] (7 bytes: counter,
 * cmd_index, the 32-bit value), truncated to 16 bits in data[6] = cmac[0], data[7] = cmac[1];
 * the CRC is computed last. The ID and the length keep these inputs apart from the commands'.
 * sign: a packed CMD_FV frame; returns the length or -EINVAL. verify: 0, -EACCES (wrong MAC),
 * -ENOMSG (not CMD_FV), -EMSGSIZE, -EINVAL. A report has no freshness beyond its 4-bit
 * counter: a recorded authentic report can be replayed (firmware/glue/README.md says what
 * that can do). */
int hc_can_secoc_sign_report(const hc_cmac_key *k, hc_can_frame *f);
int hc_can_secoc_verify_report(const hc_cmac_key *k, const hc_can_frame *f);

#ifdef __cplusplus
}
#endif

#endif
