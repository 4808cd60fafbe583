/* selftest_internal.h: output helpers shared by the self-test's parts (selftest.c). */
#ifndef HC_SELFTEST_INTERNAL_H
#define HC_SELFTEST_INTERNAL_H

#include "selftest.h"

/* "v key index 0xBITS" */
void st_value(const char *key, unsigned index, float x);
/* "c name ok" or "c name FAIL why" (counted as a failure) */
void st_check(const char *name, int ok, const char *why);
void hc_selftest_epoch_store(void);   /* st_epoch.c */

/* The core's part (selftest_core.c). */
void hc_selftest_core(void);

#endif
