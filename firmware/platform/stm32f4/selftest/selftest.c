/* selftest.c: portable self-test body, see selftest.h. C99, no stdio, no allocation. */
#include "selftest.h"
#include "selftest_internal.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "hc_can_secoc.h"

#define LINE_MAX_CHARS 160

static int g_failures;

typedef struct line_buf {
    char s[LINE_MAX_CHARS];
    unsigned n;
} line_buf;

static void lb_str(line_buf *b, const char *s)
{
    while (*s && b->n + 2u < LINE_MAX_CHARS) {
        b->s[b->n++] = *s++;
    }
}

static void lb_uint(line_buf *b, unsigned long v)
{
    char tmp[24];
    unsigned k = 0;
    do {
        tmp[k++] = (char)('0' + (int)(v % 10u));
        v /= 10u;
    } while (v && k < sizeof tmp);
    while (k && b->n + 2u < LINE_MAX_CHARS) {
        b->s[b->n++] = tmp[--k];
    }
}

static void lb_hex32(line_buf *b, uint32_t v)
{
    static const char digits[] = "0123456789abcdef";
    lb_str(b, "0x");
    for (int sh = 28; sh >= 0; sh -= 4) {
        if (b->n + 2u < LINE_MAX_CHARS) {
            b->s[b->n++] = digits[(v >> sh) & 0xFu];
        }
    }
}

static void lb_end(line_buf *b)
{
    b->s[b->n++] = '\n';
    b->s[b->n] = '\0';
    hc_selftest_write(b->s);
}

void hc_st_info(const char *text)
{
    line_buf b = {{0}, 0};
    lb_str(&b, "i ");
    lb_str(&b, text);
    lb_end(&b);
}

void hc_st_uint(const char *key, unsigned long value)
{
    line_buf b = {{0}, 0};
    lb_str(&b, "i ");
    lb_str(&b, key);
    lb_str(&b, " ");
    lb_uint(&b, value);
    lb_end(&b);
}

void hc_st_region_name(unsigned region, const char *name)
{
    line_buf b = {{0}, 0};
    lb_str(&b, "r ");
    lb_uint(&b, region);
    lb_str(&b, " ");
    lb_str(&b, name);
    lb_end(&b);
}

/* "v key index 0xBITS": the float's exact bits, so the comparison sees every ulp. */
void st_value(const char *key, unsigned index, float x)
{
    uint32_t bits;
    memcpy(&bits, &x, sizeof bits);
    line_buf b = {{0}, 0};
    lb_str(&b, "v ");
    lb_str(&b, key);
    lb_str(&b, " ");
    lb_uint(&b, index);
    lb_str(&b, " ");
    lb_hex32(&b, bits);
    lb_end(&b);
}

void st_check(const char *name, int ok, const char *why)
{
    line_buf b = {{0}, 0};
    lb_str(&b, "c ");
    lb_str(&b, name);
    lb_str(&b, ok ? " ok" : " FAIL ");
    if (!ok) {
        lb_str(&b, why);
        ++g_failures;
    }
    lb_end(&b);
}

/* libm on the target: the arm model's sinf/cosf/sqrtf/atan2f over a grid of angles. The
 * host (glibc) and newlib results are compared by the script; here the identities
 * sin^2 + cos^2 = 1 and atan2(sin, cos) = angle are checked to 4 ulp-ish bounds. */
static void selftest_libm(void)
{
    float worst_pyth = 0.0f, worst_atan = 0.0f;
    for (unsigned i = 0; i < 64u; ++i) {
        const float a = -3.1f + 0.1f * (float)i;  /* -3.1 .. 3.2 rad */
        const float s = sinf(a), c = cosf(a);
        st_value("libm.sinf", i, s);
        st_value("libm.cosf", i, c);
        st_value("libm.sqrtf", i, sqrtf(fabsf(a) + 1.0f));
        st_value("libm.atan2f", i, atan2f(s, c));
        const float pyth = fabsf(s * s + c * c - 1.0f);
        worst_pyth = pyth > worst_pyth ? pyth : worst_pyth;
        if (a > -3.14159f && a < 3.14159f) {
            const float e = fabsf(atan2f(s, c) - a);
            worst_atan = e > worst_atan ? e : worst_atan;
        }
    }
    st_check("libm.pythagoras", worst_pyth <= 4.0e-7f, "|sin^2+cos^2-1| > 4e-7");
    st_check("libm.atan2_inverse", worst_atan <= 1.0e-6f, "|atan2(sin a, cos a) - a| > 1e-6");

    hc_st_region_name(HC_ST_REGION_LIBM, "libm.sinf+cosf");
    volatile float angle = 0.7f;
    const float a = angle;
    hc_probe(2u * HC_ST_REGION_LIBM);
    const float s = sinf(a);
    const float c = cosf(a);
    hc_probe(2u * HC_ST_REGION_LIBM + 1u);
    st_value("libm.region", 0, s + c);
}

/* Operator-command authentication on the target (can/proto/hc_can_secoc.h): RFC 4493's
 * example 2 MAC, then the cost of hc_can_secoc_verify per command: genuine (one CMAC, 16 fresh
 * commands), forged (a flipped MAC bit: the CMAC of the candidate FV and of the one 16 back)
 * and replayed (the last genuine frame again). */
static void selftest_secoc(void)
{
    static const uint8_t key[16] = {0x2b, 0x7e, 0x15, 0x16, 0x28, 0xae, 0xd2, 0xa6,
                                    0xab, 0xf7, 0x15, 0x88, 0x09, 0xcf, 0x4f, 0x3c};
    static const uint8_t msg[16] = {0x6b, 0xc1, 0xbe, 0xe2, 0x2e, 0x40, 0x9f, 0x96,
                                    0xe9, 0x3d, 0x7e, 0x11, 0x73, 0x93, 0x17, 0x2a};
    static const uint8_t want[16] = {0x07, 0x0a, 0x16, 0xb4, 0x6b, 0x4d, 0x41, 0x44,
                                     0xf7, 0x9b, 0xdd, 0x9d, 0xd0, 0x4a, 0x28, 0x7c};
    static hc_cmac_key k;
    static hc_can_secoc_rx rx;
    uint8_t mac[16];
    hc_st_region_name(HC_ST_REGION_CMAC_INIT, "secoc.cmac_init(once)");
    hc_st_region_name(HC_ST_REGION_VERIFY_OK, "secoc.verify(genuine)");
    hc_st_region_name(HC_ST_REGION_VERIFY_FORGED, "secoc.verify(forged)");
    hc_st_region_name(HC_ST_REGION_VERIFY_REPLAY, "secoc.verify(replay)");
    hc_probe(2u * HC_ST_REGION_CMAC_INIT);
    hc_cmac_init(&k, key);
    hc_probe(2u * HC_ST_REGION_CMAC_INIT + 1u);
    hc_cmac(&k, msg, sizeof msg, mac);
    st_check("secoc.rfc4493_example2", memcmp(mac, want, sizeof want) == 0,
             "AES-CMAC(K, 16 bytes) differs from RFC 4493 section 4 example 2");
    hc_can_secoc_rx_init(&rx, 0);
    hc_can_frame f = {HC_CAN_ID_CMD_MODE, HC_CAN_LEN_CMD, {0}};
    int ok = 1;
    for (uint32_t fv = 1; fv <= 16u; ++fv) {
        hc_msg_cmd_mode m = {(uint8_t)(fv & 15u), HC_CMD_ARM};
        ok &= hc_can_pack_cmd_mode(&m, &f) == HC_CAN_LEN_CMD;
        ok &= hc_can_secoc_sign(&k, 0, fv, &f) == HC_CAN_LEN_CMD;
        hc_probe(2u * HC_ST_REGION_VERIFY_OK);
        const int rc = hc_can_secoc_verify(&k, &rx, &f, NULL);
        hc_probe(2u * HC_ST_REGION_VERIFY_OK + 1u);
        ok &= rc == 0;
    }
    st_check("secoc.genuine_accepted", ok && rx.last_fv[0] == 16u, "a genuine command refused");
    ok = 1;
    for (unsigned i = 0; i < 16u; ++i) {
        hc_can_frame g = f;
        g.data[5 + i % 3u] ^= (uint8_t)(1u << (i % 8u));
        hc_probe(2u * HC_ST_REGION_VERIFY_FORGED);
        const int rc = hc_can_secoc_verify(&k, &rx, &g, NULL);
        hc_probe(2u * HC_ST_REGION_VERIFY_FORGED + 1u);
        ok &= rc == -EACCES;
        hc_probe(2u * HC_ST_REGION_VERIFY_REPLAY);
        const int rr = hc_can_secoc_verify(&k, &rx, &f, NULL);
        hc_probe(2u * HC_ST_REGION_VERIFY_REPLAY + 1u);
        ok &= rr == -ESTALE;
    }
    st_check("secoc.forged_and_replayed_refused", ok && rx.last_fv[0] == 16u,
             "a forged or replayed command accepted");
    hc_cmac_wipe(&k);
}

int hc_selftest_run(void)
{
    g_failures = 0;
    hc_st_info("hinfcontact selftest v1");
    selftest_libm();
    selftest_secoc();
    hc_selftest_core();
    hc_selftest_epoch_store();
    hc_st_uint("selftest.failures", (unsigned long)g_failures);
    return g_failures;
}
