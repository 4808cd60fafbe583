/* st_generated.c: the self-test's link to codegen's generated design, built when the emitter
 * is present: hc_st_design() returns it, and hc_st_golden() runs the executor over its golden
 * vectors. mcu.mk compiles this file with -DHC_ST_GEN=<name> -DHC_ST_GEN_UPPER=<NAME> and
 * -I$(BUILD)/gen/<name> (token pasting picks <name>_design, <name>_golden_in, ...). */
#include <math.h>

#include "compensator.h"
#include "compensator_golden.h"
#include "hc_comp.h"
#include "selftest_internal.h"
#include "st_design.h"

#define ST_CAT2(a, b) a##b
#define ST_CAT(a, b) ST_CAT2(a, b)
#define ST_DESIGN ST_CAT(HC_ST_GEN, _design)
#define ST_GOLDEN_IN ST_CAT(HC_ST_GEN, _golden_in)
#define ST_GOLDEN_OUT ST_CAT(HC_ST_GEN, _golden_out)
#define ST_GOLDEN_N ST_CAT(HC_ST_GEN_UPPER, _GOLDEN_N)
#define ST_GOLDEN_TOL_REL ST_CAT(HC_ST_GEN_UPPER, _GOLDEN_TOL_REL)
#define ST_GOLDEN_TOL_SNR_DB ST_CAT(HC_ST_GEN_UPPER, _GOLDEN_TOL_SNR_DB)

const hc_design *hc_st_design(void)
{
    return &ST_DESIGN;
}

int hc_st_golden_available(void)
{
    return 1;
}

/* The executor over the golden input in two halves (the state carries over), canaries around
 * the output; error relative to the golden output's peak and SNR against the stated bounds of
 * compensator_golden.h (golden = double-precision convolution by codegen, another route). */
static float g_y[4 + 2 * ST_GOLDEN_N + 4];

void hc_st_golden(void)
{
    hc_comp c;
    st_check("golden.init", hc_comp_init(&c, &ST_DESIGN) == 0, "hc_comp_init refused the design");
    const float canary = -9876.5f;
    for (unsigned i = 0; i < sizeof g_y / sizeof g_y[0]; ++i) g_y[i] = canary;
    float *y = &g_y[4];
    const unsigned n = ST_GOLDEN_N, half = ST_GOLDEN_N / 2u;
    for (unsigned part = 0; part < 2u; ++part) {
        for (unsigned k = part ? half : 0u; k < (part ? n : half); ++k) {
            hc_comp_output(&c, ST_GOLDEN_IN[k], &y[2 * k]);
            hc_comp_update(&c, ST_GOLDEN_IN[k], &y[2 * k], &y[2 * k]);
        }
    }
    double peak = 0.0, worst = 0.0, err2 = 0.0, sig2 = 0.0;
    for (unsigned k = 0; k < n; ++k) {
        for (unsigned i = 0; i < 2u; ++i) {
            const double g = ST_GOLDEN_OUT[k][i], d = (double)y[2 * k + i] - g;
            peak = fmax(peak, fabs(g));
            worst = fmax(worst, fabs(d));
            err2 += d * d;
            sig2 += g * g;
        }
        if (k % 16u == 0u) {
            st_value("golden.y0", k, y[2 * k]);
            st_value("golden.y1", k, y[2 * k + 1]);
        }
    }
    int canary_ok = 1;
    for (unsigned i = 0; i < 4u; ++i) {
        canary_ok &= g_y[i] == canary && g_y[4 + 2 * n + i] == canary;
    }
    const double rel = peak > 0.0 ? worst / peak : worst;
    const double snr = 10.0 * log10(sig2 / (err2 > 0.0 ? err2 : 1e-300));
    hc_st_uint("golden.n", n);
    hc_st_uint("golden.rel_error_x1e9", (unsigned long)(rel * 1e9 + 0.5));
    hc_st_uint("golden.snr_db_x10", (unsigned long)(snr > 0.0 ? snr * 10.0 + 0.5 : 0.0));
    st_check("golden.rel_error", rel <= (double)ST_GOLDEN_TOL_REL, "error > the stated GOLDEN_TOL_REL of the peak");
    st_check("golden.snr", snr >= (double)ST_GOLDEN_TOL_SNR_DB, "SNR < the stated GOLDEN_TOL_SNR_DB");
    st_check("golden.canaries", canary_ok, "a write outside the output buffer");
}
