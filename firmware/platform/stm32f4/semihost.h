/* semihost.h: ARM semihosting calls (BKPT 0xAB on M-profile), used by the QEMU self-test image
 * only. On a board without a debugger attached, BKPT escalates to HardFault, so the flash
 * image never links this file (mcu.mk keeps it out; a test checks the flash image has no
 * hc_semihost_ symbol).
 *
 * QEMU: -semihosting-config enable=on,target=native sends SYS_WRITE0 text to QEMU's stderr
 * (unless a stdio chardev is given) and SYS_EXIT_EXTENDED ends QEMU with the given status.
 */
#ifndef HC_SEMIHOST_H
#define HC_SEMIHOST_H

#include <stdint.h>

#define HC_SEMIHOST_SYS_WRITE0 0x04u
#define HC_SEMIHOST_SYS_GET_CMDLINE 0x15u
#define HC_SEMIHOST_SYS_EXIT 0x18u
#define HC_SEMIHOST_SYS_EXIT_EXTENDED 0x20u
#define HC_SEMIHOST_ADP_STOPPED_APPLICATION_EXIT 0x20026u

/* Writes a NUL-terminated string to the host console. */
void hc_semihost_write0(const char *s);

/* The host's command line for the program (QEMU: the kernel name and -append text) into buf,
 * NUL-terminated. 0, or -1 when the host refuses (buf then holds ""). */
int hc_semihost_cmdline(char *buf, unsigned len);

/* Ends the emulation with exit status `code` (SYS_EXIT_EXTENDED); does not return. */
void hc_semihost_exit(int code) __attribute__((noreturn));

#endif
