/* mcu_selftest_compare.c: compares the value lines ("v key index 0xBITS") of the host and
 * the QEMU runs of the self-test (firmware/platform/stm32f4/selftest/selftest.h).
 *
 *   mcu_selftest_compare HOST.txt MCU.txt RTOL ATOL
 *
 * Both files must carry the same keys and indices in the same order. A key is one signal (e.g.
 * step.tau0 over the replayed steps, arm.v0 over the grid); its scale is the peak |host value|
 * over all its indices. Values match when their bits are equal or
 *   |mcu - host| <= ATOL + RTOL * scale(key)
 * (both NaN also matches; a NaN against a number does not): the error is judged relative to the
 * signal's peak, as in CMSIS-DSP's tests, because a value that crosses zero has no relative
 * error of its own. Prints, per key, the count, the scale, the largest absolute difference, the
 * largest difference relative to the scale and in ulps, every mismatch as "expected (host) ..
 * got (mcu) ..", and a last line "compared N values, M mismatches". Exit status 0 only when
 * M == 0 and N > 0.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_VALUES 20000
#define KEY_CHARS 64

typedef struct value {
    char key[KEY_CHARS];
    unsigned index;
    uint32_t bits;
} value;

static value g_host[MAX_VALUES], g_mcu[MAX_VALUES];

static int load(const char *path, value *out, size_t *n)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        fprintf(stderr, "mcu-selftest-compare: cannot open %s\n", path);
        return -1;
    }
    char line[256];
    unsigned lineno = 0;
    *n = 0;
    while (fgets(line, sizeof line, f)) {
        ++lineno;
        if (strncmp(line, "v ", 2) != 0) continue;
        if (*n == MAX_VALUES) {
            fprintf(stderr, "%s:%u: more than %d values\n", path, lineno, MAX_VALUES);
            fclose(f);
            return -1;
        }
        value *v = &out[*n];
        unsigned long bits;
        if (sscanf(line, "v %63s %u 0x%lx", v->key, &v->index, &bits) != 3) {
            fprintf(stderr, "%s:%u: malformed value line: %s", path, lineno, line);
            fclose(f);
            return -1;
        }
        v->bits = (uint32_t)bits;
        ++*n;
    }
    fclose(f);
    return 0;
}

static float to_float(uint32_t bits)
{
    float x;
    memcpy(&x, &bits, sizeof x);
    return x;
}

/* Distance in representable floats (ulps) between two finite floats. */
static double ulps(uint32_t a, uint32_t b)
{
    int64_t ia = (a & 0x80000000u) ? -(int64_t)(a & 0x7FFFFFFFu) : (int64_t)a;
    int64_t ib = (b & 0x80000000u) ? -(int64_t)(b & 0x7FFFFFFFu) : (int64_t)b;
    return fabs((double)(ia - ib));
}

int main(int argc, char **argv)
{
    if (argc != 5) {
        fprintf(stderr, "usage: %s HOST.txt MCU.txt RTOL ATOL\n", argv[0]);
        return 2;
    }
    const double rtol = atof(argv[3]), atol = atof(argv[4]);
    size_t nh, nm;
    if (load(argv[1], g_host, &nh) < 0 || load(argv[2], g_mcu, &nm) < 0) return 2;
    if (nh != nm) {
        printf("value count differs: expected (host) %zu, got (mcu) %zu\n", nh, nm);
    }
    const size_t n = nh < nm ? nh : nm;
    size_t mismatches = nh != nm;
    /* Per-key statistics, keys in order of first appearance; scale = peak |host value|. */
    static struct { char key[KEY_CHARS]; size_t n; double scale, abs, ulps; } keys[512];
    size_t nkeys = 0;
    for (size_t i = 0; i < nh; ++i) {
        size_t k = 0;
        while (k < nkeys && strcmp(keys[k].key, g_host[i].key) != 0) ++k;
        if (k == nkeys) {
            if (nkeys == sizeof keys / sizeof keys[0]) {
                fprintf(stderr, "mcu-selftest-compare: more than %zu keys\n", nkeys);
                return 2;
            }
            memcpy(keys[nkeys].key, g_host[i].key, KEY_CHARS);
            keys[nkeys].n = 0;
            keys[nkeys].scale = keys[nkeys].abs = keys[nkeys].ulps = 0.0;
            ++nkeys;
        }
        const double a = to_float(g_host[i].bits);
        if (isfinite(a)) keys[k].scale = fmax(keys[k].scale, fabs(a));
    }
    for (size_t i = 0; i < n; ++i) {
        const value *h = &g_host[i], *m = &g_mcu[i];
        if (strcmp(h->key, m->key) != 0 || h->index != m->index) {
            printf("value %zu: expected (host) %s[%u], got (mcu) %s[%u]\n", i, h->key, h->index,
                   m->key, m->index);
            ++mismatches;
            break;
        }
        const double a = to_float(h->bits), b = to_float(m->bits);
        size_t k = 0;
        while (k < nkeys && strcmp(keys[k].key, h->key) != 0) ++k;
        int ok;
        double d = 0.0, u = 0.0;
        if (h->bits == m->bits) {
            ok = 1;
        } else if (isnan(a) || isnan(b)) {
            ok = isnan(a) && isnan(b);
        } else {
            d = fabs(a - b);
            u = ulps(h->bits, m->bits);
            ok = d <= atol + rtol * keys[k].scale;
        }
        if (!ok) {
            printf("%s[%u]: expected (host) %.9g, got (mcu) %.9g (diff %.3g = %.3g of the key's peak "
                   "%.6g, %.0f ulps)\n", h->key, h->index, a, b, d, d / keys[k].scale, keys[k].scale, u);
            ++mismatches;
        }
        if (k < nkeys) {
            ++keys[k].n;
            keys[k].abs = fmax(keys[k].abs, d);
            keys[k].ulps = fmax(keys[k].ulps, u);
        }
    }
    for (size_t k = 0; k < nkeys; ++k) {
        printf("key %-26s n %5zu  peak %-10.4g max |diff| %-9.3g = %-9.3g of peak  max ulps %.0f\n",
               keys[k].key, keys[k].n, keys[k].scale, keys[k].abs,
               keys[k].scale > 0.0 ? keys[k].abs / keys[k].scale : 0.0, keys[k].ulps);
    }
    printf("compared %zu values (rtol %g, atol %g), %zu mismatches\n", n, rtol, atol, mismatches);
    return (mismatches == 0 && n > 0) ? 0 : 1;
}
