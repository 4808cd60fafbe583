/* selftest.c: portable self-test body, see selftest.h. C99, no stdio, no allocation. */
#include "selftest.h"
#include "selftest_internal.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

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

int hc_selftest_run(void)
{
    g_failures = 0;
    hc_st_info("hinfcontact selftest v1");
    selftest_libm();
    hc_selftest_core();
    hc_st_uint("selftest.failures", (unsigned long)g_failures);
    return g_failures;
}
