/* selftest_mcu.c: main of the QEMU netduinoplus2 self-test image. Runs the platform start-up
 * the flash image runs (clock tree from the board config, here with ready-polling off), checks
 * the instruction counter against loops of known length, runs the portable self-test, reports
 * the stack high-water mark, and exits through semihosting with the number of failures. */
#include <stdint.h>
#include <string.h>

#include "../qemu/probe.h"
#include "../semihost.h"
#include "../stm32f4_platform.h"
#include "selftest.h"
#include "selftest_internal.h"

#define HC_STACK_PAINT 0x5AA5C33Cu   /* startup.S */

extern uint32_t _sstack, _estack;

void hc_selftest_write(const char *line)
{
    hc_semihost_write0(line);
}

void hc_stm32_fault(uint32_t exception, const uint32_t *frame)
{
    hc_st_uint("fault.exception", exception);
    hc_st_uint("fault.pc", frame[6]);
    hc_st_uint("fault.cfsr", SCB->CFSR);
    hc_semihost_exit(100 + (int)exception);
}

void hc_stm32_halt(void)
{
    hc_semihost_exit(99);
}

static unsigned long stack_used_bytes(void)
{
    const uint32_t *p = &_sstack;
    while (p < &_estack && *p == HC_STACK_PAINT) {
        ++p;
    }
    return (unsigned long)((uintptr_t)&_estack - (uintptr_t)p);
}

int main(void)
{
    int failures = 0;
    hc_st_info(hc_stm32_board.board);
    const int rc = hc_clock_init(&hc_stm32_board);
    hc_st_uint("clock.init_ok", rc == 0);
    failures += rc != 0;

    /* The counter check: regions 1 and 2 must differ by exactly 3 x 1000 instructions. */
    hc_st_region_name(HC_ST_REGION_EMPTY, "empty");
    hc_st_region_name(HC_ST_REGION_LOOP_1000, "known_loop_1000");
    hc_st_region_name(HC_ST_REGION_LOOP_2000, "known_loop_2000");
    hc_probe(2u * HC_ST_REGION_EMPTY);
    hc_probe(2u * HC_ST_REGION_EMPTY + 1u);
    hc_probe(2u * HC_ST_REGION_LOOP_1000);
    hc_probe_known_loop(1000u);
    hc_probe(2u * HC_ST_REGION_LOOP_1000 + 1u);
    hc_probe(2u * HC_ST_REGION_LOOP_2000);
    hc_probe_known_loop(2000u);
    hc_probe(2u * HC_ST_REGION_LOOP_2000 + 1u);

    failures += hc_selftest_run();

    /* The exit-status path must be able to report a failure: with the word hc-inject-failure
     * on the command line (qemu -append) one check fails on purpose. */
    static char cmdline[128];
    if (hc_semihost_cmdline(cmdline, sizeof cmdline) == 0 && strstr(cmdline, "hc-inject-failure")) {
        st_check("injected.failure", 0, "injected by the command line hc-inject-failure");
        ++failures;
    }
    hc_st_uint("stack.used_bytes", stack_used_bytes());
    hc_st_uint("stack.size_bytes", (unsigned long)((uintptr_t)&_estack - (uintptr_t)&_sstack));
    hc_semihost_exit(failures);
}
