/* semihost.c: see semihost.h. */
#include "semihost.h"

static uint32_t semihost_call(uint32_t op, const void *arg)
{
    register uint32_t r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void hc_semihost_write0(const char *s)
{
    (void)semihost_call(HC_SEMIHOST_SYS_WRITE0, s);
}

int hc_semihost_cmdline(char *buf, unsigned len)
{
    if (len == 0u) {
        return -1;
    }
    buf[0] = '\0';
    uint32_t block[2] = {(uint32_t)(uintptr_t)buf, len - 1u};
    if (semihost_call(HC_SEMIHOST_SYS_GET_CMDLINE, block) != 0u) {
        buf[0] = '\0';
        return -1;
    }
    buf[block[1] < len ? block[1] : len - 1u] = '\0';
    return 0;
}

void hc_semihost_exit(int code)
{
    const uint32_t block[2] = {HC_SEMIHOST_ADP_STOPPED_APPLICATION_EXIT, (uint32_t)code};
    (void)semihost_call(HC_SEMIHOST_SYS_EXIT_EXTENDED, block);
    /* A host without SYS_EXIT_EXTENDED: plain SYS_EXIT can say only "stopped" or not. */
    (void)semihost_call(HC_SEMIHOST_SYS_EXIT,
                        (const void *)(uintptr_t)(code == 0 ? HC_SEMIHOST_ADP_STOPPED_APPLICATION_EXIT
                                                            : 0x20023u /* ADP_Stopped_RunTimeErrorUnknown */));
    for (;;) {
    }
}
