/* selftest.h: the self-test that runs the same source on the host (gcc, x86-64) and on the
 * Cortex-M4F under QEMU, so the two outputs can be compared value by value.
 *
 * Output is one line per item, text only (no printf, so the MCU needs no newlib stdio):
 *   v <key> <index> 0x<float bits>   a value the comparison script checks host vs MCU
 *   c <name> ok | c <name> FAIL <why> an internal check (both builds must pass it)
 *   r <region> <name>                 a region that the MCU build measures with probes
 *   i <text>                          information, not compared
 * hc_selftest_run() returns the number of failed internal checks.
 *
 * Platform hooks, defined once per build: hc_selftest_write() (stdout / semihosting) and
 * hc_probe() (an empty function on the host; the instruction-count marker of
 * qemu/probe.S on the MCU).
 */
#ifndef HC_SELFTEST_H
#define HC_SELFTEST_H

/* Regions measured by instruction count (region r: probes 2r and 2r + 1). Never renumber:
 * the report script and README refer to them. */
enum hc_selftest_region {
    HC_ST_REGION_EMPTY = 0,       /* nothing: the markers' own overhead */
    HC_ST_REGION_LOOP_1000 = 1,   /* hc_probe_known_loop(1000): 3002 + overhead */
    HC_ST_REGION_LOOP_2000 = 2,   /* hc_probe_known_loop(2000): 6002 + overhead */
    HC_ST_REGION_LIBM = 3,        /* sinf + cosf of one angle */
    HC_ST_REGION_STEP = 4,        /* hc_ctrl_step while RUNNING: guard + eqs 3-4 + limits */
    HC_ST_REGION_ARM = 5,         /* hc_arm_evaluate: kinematics, J, Jdot qd, M, v (eq 1) */
    HC_ST_REGION_COMP = 6,        /* hc_comp_output + hc_comp_update of the design */
    HC_ST_REGION_STEP_DISABLED = 7, /* hc_ctrl_step while DISABLED: guard + zero output */
    HC_ST_REGION_UNPACK = 8,      /* can/proto: the step's two sensor frames */
    HC_ST_REGION_PACK = 9,        /* can/proto: the torque frame */
    HC_ST_REGION_FULL = 10,       /* unpack + hc_ctrl_step + pack: the whole step */
    HC_ST_REGION_CMAC_INIT = 11,  /* hc_cmac_init: AES key schedule + CMAC subkeys (once) */
    HC_ST_REGION_VERIFY_OK = 12,  /* hc_can_secoc_verify of a genuine command (1 CMAC) */
    HC_ST_REGION_VERIFY_FORGED = 13, /* ... of a forged one (MAC wrong: 2 CMACs) */
    HC_ST_REGION_VERIFY_REPLAY = 14, /* ... of a replayed one (2 CMACs, the 2nd matches) */
    HC_ST_REGION_COUNT = 16
};

void hc_selftest_write(const char *line);
void hc_probe(unsigned tag);

int hc_selftest_run(void);

/* Line helpers, exposed for the platform mains. */
void hc_st_info(const char *text);
void hc_st_region_name(unsigned region, const char *name);
void hc_st_uint(const char *key, unsigned long value);   /* "i <key> <value>" */

#endif
