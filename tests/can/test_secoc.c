/* test_secoc.c: AES-128 against FIPS-197 appendix C.1, AES-CMAC against the RFC 4493 test
 * vectors (subkeys and examples 1-4), and the SecOC-style command authentication against MACs
 * computed by an independent implementation (Python `cryptography` CMAC over the documented
 * authenticated data), plus freshness, replay and tamper cases. */
#include <errno.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "hc_can_e2e.h"
#include "hc_can_msgs.h"
#include "hc_can_secoc.h"

static size_t hex(const char *s, uint8_t *out)
{
    size_t n = 0;
    while (s[0] && s[1]) {
        char b[3] = { s[0], s[1], 0 };
        if (s[0] == ' ') {
            ++s;
            continue;
        }
        out[n++] = (uint8_t)strtoul(b, NULL, 16);
        s += 2;
    }
    return n;
}

static void assert_bytes(const char *want_hex, const uint8_t *got, size_t n)
{
    uint8_t want[64];
    size_t m = hex(want_hex, want), i;
    if (m != n || memcmp(want, got, n) != 0) {
        printf("expected %s\ngot      ", want_hex);
        for (i = 0; i < n; ++i) {
            printf("%02x", got[i]);
        }
        printf("\n");
    }
    assert_int_equal(m, n);
    assert_memory_equal(want, got, n);
}

static const char *rfc_key = "2b7e151628aed2a6abf7158809cf4f3c";
static const char *rfc_msg = "6bc1bee22e409f96e93d7e117393172a ae2d8a571e03ac9c9eb76fac45af8e51"
                             " 30c81c46a35ce411e5fbc1191a0a52eff69f2445df4f9b17ad2b417be66c3710";

static void test_aes_fips197(void **st)
{
    uint8_t key[16], pt[16], ct[16];
    hc_aes128 a;
    (void)st;
    hex("000102030405060708090a0b0c0d0e0f", key);
    hex("00112233445566778899aabbccddeeff", pt);
    hc_aes128_init(&a, key);
    hc_aes128_encrypt(&a, pt, ct);
    assert_bytes("69c4e0d86a7b0430d8cdb78070b4c55a", ct, 16);
}

static void test_cmac_rfc4493(void **st)
{
    uint8_t key[16], msg[64], mac[16];
    hc_cmac_key k;
    (void)st;
    hex(rfc_key, key);
    assert_int_equal(hex(rfc_msg, msg), 64);
    hc_cmac_init(&k, key);
    assert_bytes("fbeed618357133667c85e08f7236a8de", k.k1, 16);
    assert_bytes("f7ddac306ae266ccf90bc11ee46d513b", k.k2, 16);
    hc_cmac(&k, NULL, 0, mac);
    assert_bytes("bb1d6929e95937287fa37d129b756746", mac, 16);
    hc_cmac(&k, msg, 16, mac);
    assert_bytes("070a16b46b4d4144f79bdd9dd04a287c", mac, 16);
    hc_cmac(&k, msg, 40, mac);
    assert_bytes("dfa66747de9ae63030ca32611497c827", mac, 16);
    hc_cmac(&k, msg, 64, mac);
    assert_bytes("51f0bebf7e3b9d92fc49741779363cfe", mac, 16);
    hc_cmac_wipe(&k);
    {
        hc_cmac_key z;
        memset(&z, 0, sizeof z);
        assert_memory_equal(&k, &z, sizeof k);
    }
}

static void init_key(hc_cmac_key *k)
{
    uint8_t key[16];
    hex(rfc_key, key);
    hc_cmac_init(k, key);
}

static void test_sign_golden(void **st)
{
    /* Authenticated data 80 00 | 11 00 00 00 | 01 00 00 00 | 00 00 00 00 (id, data[1..4],
     * fv 1 LE, epoch 0 LE): CMAC (openssl mac -cipher AES-128-CBC CMAC) = b41805b0..., so
     * data[5..7] = B4 18 05; CRC over 80 00 11 00 00 00 B4 18 05 = 0x01. */
    hc_cmac_key k;
    hc_msg_cmd_mode cm = { 1, HC_CMD_ARM };
    hc_msg_cmd_pos cp = { 2, 2.0f, 1.5f };
    hc_can_frame f;
    (void)st;
    init_key(&k);
    assert_int_equal(hc_can_pack_cmd_mode(&cm, &f), 8);
    assert_int_equal(hc_can_secoc_sign(&k, 0, 1, &f), 8);
    assert_bytes("0111000000B41805", f.data, 8);
    /* the same with epoch 0x0A0B0C0D (0d 0c 0b 0a at the end): CMAC e966a486... */
    assert_int_equal(hc_can_secoc_sign(&k, 0x0A0B0C0Du, 1, &f), 8);
    assert_bytes("8411000000E966A4", f.data, 8);
    /* CMD_X_D golden of test_proto.c with fv 0x12345672 (low nibble 2 = seq), epoch 0:
     * CMAC of 81 00 02 D4 30 0F 72 56 34 12 00 00 00 00 = 5f8d46bd... */
    assert_int_equal(hc_can_pack_cmd_pos(HC_CAN_ID_CMD_X_D, &cp, &f), 8);
    assert_int_equal(hc_can_secoc_sign(&k, 0, 0x12345672u, &f), 8);
    assert_bytes("A402D4300F5F8D46", f.data, 8);
    /* still a valid frame for the E2E layer */
    assert_int_equal(hc_can_validate(&f, NULL), 0);
    /* counter and freshness must agree; fv 0 is reserved; only command IDs */
    assert_int_equal(hc_can_secoc_sign(&k, 0, 0x12345673u, &f), -EINVAL);
    assert_int_equal(hc_can_secoc_sign(&k, 0, 0, &f), -EINVAL);
    f.id = HC_CAN_ID_TORQUE;
    assert_int_equal(hc_can_secoc_sign(&k, 0, 0x12345672u, &f), -EINVAL);
}

/* CMD_FV reports: the epoch report 101#..53 07 00 00 00 signed: CMAC of 01 01 53 07 00 00 00
 * (openssl mac -cipher AES-128-CBC CMAC) = 35d7b336..., so data[6..7] = 35 D7; CRC over
 * 01 01 53 07 00 00 00 35 D7 = 0x02. Any changed bit, or a MAC made without the key, fails. */
static void test_report_mac(void **st)
{
    hc_cmac_key k, wrong;
    uint8_t other[16] = { 1 };
    hc_msg_cmd_fv v = { 3, HC_CMD_FV_EPOCH, 7u, 0, 0, 0 };
    hc_can_frame f, g;
    (void)st;
    init_key(&k);
    hc_cmac_init(&wrong, other);
    assert_int_equal(hc_can_pack_cmd_fv(&v, &f), 8);
    assert_int_equal(hc_can_secoc_verify_report(&k, &f), -EACCES);   /* unsigned */
    assert_int_equal(hc_can_secoc_sign_report(&k, &f), 8);
    assert_bytes("02530700000035D7", f.data, 8);
    assert_int_equal(hc_can_validate(&f, NULL), 0);
    assert_int_equal(hc_can_secoc_verify_report(&k, &f), 0);
    assert_int_equal(hc_can_secoc_verify_report(&wrong, &f), -EACCES);
    for (unsigned bit = 8; bit < 64; ++bit) {   /* every bit but the CRC's, CRC fixed */
        g = f;
        g.data[bit / 8] ^= (uint8_t)(1u << (bit % 8));
        g.data[0] = hc_can_frame_crc(&g);
        assert_int_equal(hc_can_secoc_verify_report(&k, &g), -EACCES);
    }
    g = f;
    g.id = HC_CAN_ID_CMD_MODE;
    assert_int_equal(hc_can_secoc_verify_report(&k, &g), -ENOMSG);
    assert_int_equal(hc_can_secoc_sign_report(&k, &g), -EINVAL);
    g = f;
    g.len = 7;
    assert_int_equal(hc_can_secoc_verify_report(&k, &g), -EMSGSIZE);
}

static void signed_mode(const hc_cmac_key *k, uint32_t fv, uint8_t cmd, hc_can_frame *f)
{
    hc_msg_cmd_mode cm;
    cm.seq = (uint8_t)(fv & 15u);
    cm.cmd = cmd;
    assert_int_equal(hc_can_pack_cmd_mode(&cm, f), 8);
    assert_int_equal(hc_can_secoc_sign(k, 0, fv, f), 8);
}

static void cm_epoch(const hc_cmac_key *k, uint32_t epoch, uint32_t fv, uint8_t cmd,
                     hc_can_frame *f)
{
    hc_msg_cmd_mode cm;
    cm.seq = (uint8_t)(fv & 15u);
    cm.cmd = cmd;
    assert_int_equal(hc_can_pack_cmd_mode(&cm, f), 8);
    assert_int_equal(hc_can_secoc_sign(k, epoch, fv, f), 8);
}

static void test_verify(void **st)
{
    hc_cmac_key k, wrong;
    hc_can_secoc_rx rx;
    hc_can_frame f, f1, g;
    uint8_t other[16] = { 1 };
    uint32_t fv = 0;
    (void)st;
    init_key(&k);
    hc_cmac_init(&wrong, other);
    hc_can_secoc_rx_init(&rx, 0);
    signed_mode(&k, 1, HC_CMD_ARM, &f1);
    assert_int_equal(hc_can_secoc_verify(&k, &rx, &f1, &fv), 0);
    assert_int_equal(fv, 1);
    assert_int_equal(hc_can_secoc_verify(&k, &rx, &f1, NULL), -ESTALE); /* replay */
    signed_mode(&k, 2, HC_CMD_RUN, &f);
    g = f;
    assert_int_equal(hc_can_secoc_verify(&wrong, &rx, &f, NULL), -EACCES); /* wrong key */
    f.data[1] = (uint8_t)((f.data[1] & 0x0F) | (HC_CMD_DISARM << 4)); /* tampered, CRC fixed */
    f.data[0] = hc_can_frame_crc(&f);
    assert_int_equal(hc_can_secoc_verify(&k, &rx, &f, NULL), -EACCES);
    assert_int_equal(hc_can_secoc_verify(&k, &rx, &g, &fv), 0);
    assert_int_equal(fv, 2);
    assert_int_equal(hc_can_secoc_verify(&k, &rx, &f1, NULL), -ESTALE); /* older replay */
    signed_mode(&k, 9, HC_CMD_DISARM, &f); /* frames 3..8 lost: still inside the window */
    assert_int_equal(hc_can_secoc_verify(&k, &rx, &f, &fv), 0);
    assert_int_equal(fv, 9);
    signed_mode(&k, 9 + 17, HC_CMD_ARM, &f); /* 17 ahead: out of the window */
    assert_int_equal(hc_can_secoc_verify(&k, &rx, &f, NULL), -EACCES);
    signed_mode(&k, 20, HC_CMD_ARM, &f); /* across a 16 boundary */
    assert_int_equal(hc_can_secoc_verify(&k, &rx, &f, &fv), 0);
    assert_int_equal(fv, 20);
    /* freshness is per command ID: CMD_X_D starts from its own 0 */
    {
        hc_msg_cmd_pos cp = { 1, 0.5f, 0.0f };
        assert_int_equal(hc_can_pack_cmd_pos(HC_CAN_ID_CMD_X_D, &cp, &g), 8);
        assert_int_equal(hc_can_secoc_sign(&k, 0, 1, &g), 8);
        assert_int_equal(hc_can_secoc_verify(&k, &rx, &g, &fv), 0);
        assert_int_equal(fv, 1);
    }
    assert_int_equal(rx.accepted, 5);
    assert_int_equal(rx.replays, 2);
    assert_int_equal(rx.mac_failures, 3);
    g.id = HC_CAN_ID_HEARTBEAT;
    assert_int_equal(hc_can_secoc_verify(&k, &rx, &g, NULL), -ENOMSG);
    g.id = HC_CAN_ID_CMD_MODE;
    g.len = 7;
    assert_int_equal(hc_can_secoc_verify(&k, &rx, &g, NULL), -EMSGSIZE);
    assert_int_equal(hc_can_secoc_verify(NULL, &rx, &g, NULL), -EINVAL);
    /* a frame signed in another boot epoch fails the MAC, whatever its FV */
    {
        hc_can_secoc_rx rx2;
        hc_can_secoc_rx_init(&rx2, 8);
        signed_mode(&k, 1, HC_CMD_ARM, &f); /* epoch 0 */
        assert_int_equal(hc_can_secoc_verify(&k, &rx2, &f, NULL), -EACCES);
        hc_can_secoc_rx_init(&rx2, 7);
        cm_epoch(&k, 7, 1, HC_CMD_ARM, &f);
        assert_int_equal(hc_can_secoc_verify(&k, &rx2, &f, NULL), 0);
        hc_can_secoc_rx_init(&rx2, 8); /* the next boot: the epoch-7 frame is refused */
        assert_int_equal(hc_can_secoc_verify(&k, &rx2, &f, NULL), -EACCES);
        assert_int_equal(rx2.last_fv[0], 0);
    }
    /* an exhausted 32-bit freshness counter is refused, never wrapped */
    rx.last_fv[0] = 0xFFFFFFF5u;
    signed_mode(&k, 0xFFFFFFF4u, HC_CMD_ARM, &f);
    assert_int_equal(hc_can_secoc_verify(&k, &rx, &f, NULL), -ESTALE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_aes_fips197),
        cmocka_unit_test(test_cmac_rfc4493),
        cmocka_unit_test(test_sign_golden),
        cmocka_unit_test(test_report_mac),
        cmocka_unit_test(test_verify),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
