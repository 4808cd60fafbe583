/* hc_can_secoc.c: AES-128 (FIPS-197, encryption only), AES-CMAC (RFC 4493) and the SecOC-style
 * authentication of operator commands (see hc_can_secoc.h). Byte-oriented, table S-box, no
 * allocation; constant-time MAC comparison. */
#include "hc_can_secoc.h"

#include <errno.h>
#include <string.h>

#include "hc_can_e2e.h"

static const uint8_t sbox[256] = {
    0x63, 0x7c, 0x77, 0x7b, 0xf2, 0x6b, 0x6f, 0xc5, 0x30, 0x01, 0x67, 0x2b, 0xfe, 0xd7, 0xab, 0x76,
    0xca, 0x82, 0xc9, 0x7d, 0xfa, 0x59, 0x47, 0xf0, 0xad, 0xd4, 0xa2, 0xaf, 0x9c, 0xa4, 0x72, 0xc0,
    0xb7, 0xfd, 0x93, 0x26, 0x36, 0x3f, 0xf7, 0xcc, 0x34, 0xa5, 0xe5, 0xf1, 0x71, 0xd8, 0x31, 0x15,
    0x04, 0xc7, 0x23, 0xc3, 0x18, 0x96, 0x05, 0x9a, 0x07, 0x12, 0x80, 0xe2, 0xeb, 0x27, 0xb2, 0x75,
    0x09, 0x83, 0x2c, 0x1a, 0x1b, 0x6e, 0x5a, 0xa0, 0x52, 0x3b, 0xd6, 0xb3, 0x29, 0xe3, 0x2f, 0x84,
    0x53, 0xd1, 0x00, 0xed, 0x20, 0xfc, 0xb1, 0x5b, 0x6a, 0xcb, 0xbe, 0x39, 0x4a, 0x4c, 0x58, 0xcf,
    0xd0, 0xef, 0xaa, 0xfb, 0x43, 0x4d, 0x33, 0x85, 0x45, 0xf9, 0x02, 0x7f, 0x50, 0x3c, 0x9f, 0xa8,
    0x51, 0xa3, 0x40, 0x8f, 0x92, 0x9d, 0x38, 0xf5, 0xbc, 0xb6, 0xda, 0x21, 0x10, 0xff, 0xf3, 0xd2,
    0xcd, 0x0c, 0x13, 0xec, 0x5f, 0x97, 0x44, 0x17, 0xc4, 0xa7, 0x7e, 0x3d, 0x64, 0x5d, 0x19, 0x73,
    0x60, 0x81, 0x4f, 0xdc, 0x22, 0x2a, 0x90, 0x88, 0x46, 0xee, 0xb8, 0x14, 0xde, 0x5e, 0x0b, 0xdb,
    0xe0, 0x32, 0x3a, 0x0a, 0x49, 0x06, 0x24, 0x5c, 0xc2, 0xd3, 0xac, 0x62, 0x91, 0x95, 0xe4, 0x79,
    0xe7, 0xc8, 0x37, 0x6d, 0x8d, 0xd5, 0x4e, 0xa9, 0x6c, 0x56, 0xf4, 0xea, 0x65, 0x7a, 0xae, 0x08,
    0xba, 0x78, 0x25, 0x2e, 0x1c, 0xa6, 0xb4, 0xc6, 0xe8, 0xdd, 0x74, 0x1f, 0x4b, 0xbd, 0x8b, 0x8a,
    0x70, 0x3e, 0xb5, 0x66, 0x48, 0x03, 0xf6, 0x0e, 0x61, 0x35, 0x57, 0xb9, 0x86, 0xc1, 0x1d, 0x9e,
    0xe1, 0xf8, 0x98, 0x11, 0x69, 0xd9, 0x8e, 0x94, 0x9b, 0x1e, 0x87, 0xe9, 0xce, 0x55, 0x28, 0xdf,
    0x8c, 0xa1, 0x89, 0x0d, 0xbf, 0xe6, 0x42, 0x68, 0x41, 0x99, 0x2d, 0x0f, 0xb0, 0x54, 0xbb, 0x16,
};

static uint8_t xtime(uint8_t x)
{
    return (uint8_t)(((unsigned)x << 1) ^ ((x & 0x80u) ? 0x1Bu : 0u));
}

void hc_aes128_init(hc_aes128 *ctx, const uint8_t key[16])
{
    uint8_t *w = ctx->round_keys;
    uint8_t rcon = 1;
    unsigned i;
    memcpy(w, key, 16);
    for (i = 16; i < 176; i += 4) {
        uint8_t t[4];
        memcpy(t, w + i - 4, 4);
        if (i % 16 == 0) { /* RotWord, SubWord, Rcon (FIPS-197 5.2) */
            uint8_t t0 = t[0];
            t[0] = (uint8_t)(sbox[t[1]] ^ rcon);
            t[1] = sbox[t[2]];
            t[2] = sbox[t[3]];
            t[3] = sbox[t0];
            rcon = xtime(rcon);
        }
        w[i + 0] = (uint8_t)(w[i - 16 + 0] ^ t[0]);
        w[i + 1] = (uint8_t)(w[i - 16 + 1] ^ t[1]);
        w[i + 2] = (uint8_t)(w[i - 16 + 2] ^ t[2]);
        w[i + 3] = (uint8_t)(w[i - 16 + 3] ^ t[3]);
    }
}

void hc_aes128_encrypt(const hc_aes128 *ctx, const uint8_t in[16], uint8_t out[16])
{
    uint8_t s[16], t[16];
    unsigned r, i, c;
    for (i = 0; i < 16; ++i) {
        s[i] = (uint8_t)(in[i] ^ ctx->round_keys[i]);
    }
    for (r = 1; r <= 10; ++r) {
        /* SubBytes and ShiftRows: state byte i is row i % 4, column i / 4 */
        for (i = 0; i < 16; ++i) {
            unsigned row = i % 4, col = i / 4;
            t[i] = sbox[s[row + 4 * ((col + row) % 4)]];
        }
        if (r < 10) { /* MixColumns */
            for (c = 0; c < 4; ++c) {
                uint8_t *a = t + 4 * c;
                uint8_t a0 = a[0], a1 = a[1], a2 = a[2], a3 = a[3];
                uint8_t all = (uint8_t)(a0 ^ a1 ^ a2 ^ a3);
                a[0] = (uint8_t)(a0 ^ all ^ xtime((uint8_t)(a0 ^ a1)));
                a[1] = (uint8_t)(a1 ^ all ^ xtime((uint8_t)(a1 ^ a2)));
                a[2] = (uint8_t)(a2 ^ all ^ xtime((uint8_t)(a2 ^ a3)));
                a[3] = (uint8_t)(a3 ^ all ^ xtime((uint8_t)(a3 ^ a0)));
            }
        }
        for (i = 0; i < 16; ++i) {
            s[i] = (uint8_t)(t[i] ^ ctx->round_keys[16 * r + i]);
        }
    }
    memcpy(out, s, 16);
}

/* RFC 4493 2.3: doubling in GF(2^128), Rb = 0x87 */
static void dbl(const uint8_t in[16], uint8_t out[16])
{
    uint8_t carry = (uint8_t)(in[0] >> 7);
    unsigned i;
    for (i = 0; i < 15; ++i) {
        out[i] = (uint8_t)((unsigned)in[i] << 1 | in[i + 1] >> 7);
    }
    out[15] = (uint8_t)(((unsigned)in[15] << 1) ^ (carry ? 0x87u : 0u));
}

void hc_cmac_init(hc_cmac_key *k, const uint8_t key[16])
{
    uint8_t zero[16] = { 0 }, l[16];
    hc_aes128_init(&k->aes, key);
    hc_aes128_encrypt(&k->aes, zero, l);
    dbl(l, k->k1);
    dbl(k->k1, k->k2);
    memset(l, 0, sizeof l);
}

void hc_cmac(const hc_cmac_key *k, const uint8_t *msg, size_t n, uint8_t mac[16])
{
    uint8_t x[16] = { 0 }, last[16];
    size_t blocks = n == 0 ? 1 : (n + 15) / 16, b, i;
    int complete = n != 0 && n % 16 == 0;
    for (b = 0; b + 1 < blocks; ++b) {
        for (i = 0; i < 16; ++i) {
            x[i] ^= msg[16 * b + i];
        }
        hc_aes128_encrypt(&k->aes, x, x);
    }
    memset(last, 0, sizeof last);
    {
        size_t rem = n - 16 * (blocks - 1);
        if (rem) {
            memcpy(last, msg + 16 * (blocks - 1), rem);
        }
        if (!complete) {
            last[rem] = 0x80;
        }
    }
    for (i = 0; i < 16; ++i) {
        x[i] ^= (uint8_t)(last[i] ^ (complete ? k->k1[i] : k->k2[i]));
    }
    hc_aes128_encrypt(&k->aes, x, mac);
}

void hc_cmac_wipe(hc_cmac_key *k)
{
    volatile uint8_t *p = (volatile uint8_t *)k;
    size_t i;
    for (i = 0; i < sizeof *k; ++i) {
        p[i] = 0;
    }
}

static int cmd_index(uint32_t id)
{
    return id >= HC_CAN_ID_CMD_MODE && id <= HC_CAN_ID_CMD_FZ_D ? (int)(id - HC_CAN_ID_CMD_MODE)
                                                                : -1;
}

static void put_le32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)((v >> 8) & 0xFFu);
    p[2] = (uint8_t)((v >> 16) & 0xFFu);
    p[3] = (uint8_t)((v >> 24) & 0xFFu);
}

/* 24-bit truncated MAC over [id lo, id hi, data[1..4], fv LE, epoch LE] */
static void frame_mac(const hc_cmac_key *k, const hc_can_frame *f, uint32_t epoch, uint32_t fv,
                      uint8_t out[3])
{
    uint8_t ad[14], t[16];
    ad[0] = (uint8_t)(f->id & 0xFFu);
    ad[1] = (uint8_t)((f->id >> 8) & 0xFFu);
    memcpy(ad + 2, f->data + 1, 4);
    put_le32(ad + 6, fv);
    put_le32(ad + 10, epoch);
    hc_cmac(k, ad, sizeof ad, t);
    memcpy(out, t, 3);
}

static int mac_equal(const uint8_t a[3], const uint8_t b[3])
{
    return ((a[0] ^ b[0]) | (a[1] ^ b[1]) | (a[2] ^ b[2])) == 0;
}

int hc_can_secoc_sign(const hc_cmac_key *k, uint32_t epoch, uint32_t fv, hc_can_frame *f)
{
    if (!k || !f || cmd_index(f->id) < 0 || f->len != HC_CAN_LEN_CMD ||
        (f->data[1] & 0x0Fu) != (fv & 0x0Fu) || fv == 0) {
        return -EINVAL;
    }
    frame_mac(k, f, epoch, fv, f->data + 5);
    f->data[0] = hc_can_frame_crc(f);
    return f->len;
}

void hc_can_secoc_rx_init(hc_can_secoc_rx *rx, uint32_t epoch)
{
    memset(rx, 0, sizeof *rx);
    rx->epoch = epoch;
}

int hc_can_secoc_verify(const hc_cmac_key *k, hc_can_secoc_rx *rx, const hc_can_frame *f,
                        uint32_t *fv_out)
{
    uint8_t mac[3];
    uint32_t last, cand;
    int idx;
    if (!k || !rx || !f) {
        return -EINVAL;
    }
    idx = cmd_index(f->id);
    if (idx < 0) {
        return -ENOMSG;
    }
    if (f->len != HC_CAN_LEN_CMD) {
        return -EMSGSIZE;
    }
    last = rx->last_fv[idx];
    cand = (last & ~(uint32_t)0x0F) | (f->data[1] & 0x0Fu);
    if (cand <= last) {
        cand += 16u;
        if (cand <= last) { /* the 32-bit freshness counter is exhausted: rekey */
            rx->replays++;
            return -ESTALE;
        }
    }
    frame_mac(k, f, rx->epoch, cand, mac);
    if (mac_equal(mac, f->data + 5)) {
        rx->last_fv[idx] = cand;
        rx->accepted++;
        if (fv_out) {
            *fv_out = cand;
        }
        return 0;
    }
    if (cand >= 16u) { /* authentic but old: a replay of the frame 16 values back or earlier */
        uint32_t old = cand - 16u;
        frame_mac(k, f, rx->epoch, old, mac);
        if (old != 0 && mac_equal(mac, f->data + 5)) {
            rx->replays++;
            return -ESTALE;
        }
    }
    rx->mac_failures++;
    return -EACCES;
}

static void report_mac(const hc_cmac_key *k, const hc_can_frame *f, uint8_t out[2])
{
    uint8_t ad[7], t[16];
    ad[0] = (uint8_t)(f->id & 0xFFu);
    ad[1] = (uint8_t)((f->id >> 8) & 0xFFu);
    memcpy(ad + 2, f->data + 1, 5);
    hc_cmac(k, ad, sizeof ad, t);
    out[0] = t[0];
    out[1] = t[1];
}

int hc_can_secoc_sign_report(const hc_cmac_key *k, hc_can_frame *f)
{
    if (!k || !f || f->id != HC_CAN_ID_CMD_FV || f->len != HC_CAN_LEN_CMD_FV) {
        return -EINVAL;
    }
    report_mac(k, f, f->data + 6);
    f->data[0] = hc_can_frame_crc(f);
    return f->len;
}

int hc_can_secoc_verify_report(const hc_cmac_key *k, const hc_can_frame *f)
{
    uint8_t mac[2];
    if (!k || !f) {
        return -EINVAL;
    }
    if (f->id != HC_CAN_ID_CMD_FV) {
        return -ENOMSG;
    }
    if (f->len != HC_CAN_LEN_CMD_FV) {
        return -EMSGSIZE;
    }
    report_mac(k, f, mac);
    return ((mac[0] ^ f->data[6]) | (mac[1] ^ f->data[7])) == 0 ? 0 : -EACCES;
}
