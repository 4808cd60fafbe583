/* selftest_host.c: the host build of the self-test (gcc, x86-64), the reference the QEMU run
 * is compared with. Prints to stdout; exit status = failed internal checks (0: all passed). */
#include <stdio.h>

#include "selftest.h"

void hc_selftest_write(const char *line)
{
    fputs(line, stdout);
}

void hc_probe(unsigned tag)
{
    (void)tag;   /* instruction counts are measured on the MCU build only */
}

int main(void)
{
    return hc_selftest_run() == 0 ? 0 : 1;
}
