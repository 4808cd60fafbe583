/* probe.S: the marker table of probe.h and a loop of known instruction count. */
    .syntax unified
    .cpu cortex-m4
    .thumb

    .section .text.hc_probe_table,"ax",%progbits
    .align 2
    .global hc_probe_table
    .type hc_probe_table, %function
    .thumb_func
hc_probe_table:
    .rept 32              /* HC_PROBE_ENTRIES 16-bit `bx lr`, one per tag */
    bx    lr
    .endr
    .size hc_probe_table, . - hc_probe_table

/* void hc_probe(unsigned tag): the callable form, for code that cannot use the HC_PROBE
 * macro (portable code with the tag in a variable). Constant overhead for every tag. */
    .global hc_probe
    .type hc_probe, %function
    .thumb_func
hc_probe:
    adr   r1, hc_probe_table
    add   r1, r1, r0, lsl #1
    orr   r1, r1, #1
    bx    r1
    .size hc_probe, . - hc_probe

/* void hc_probe_known_loop(unsigned n), n >= 1: exactly 3 * n + 2 instructions from its
 * first to its last (mov; n x (subs, nop, bne); bx lr). The caller's bl is not counted. */
    .section .text.hc_probe_known_loop,"ax",%progbits
    .align 2
    .global hc_probe_known_loop
    .type hc_probe_known_loop, %function
    .thumb_func
hc_probe_known_loop:
    mov   r1, r0          /* 1 */
1:  subs  r1, r1, #1      /* n */
    nop                   /* n */
    bne   1b              /* n */
    bx    lr              /* 1 */
    .size hc_probe_known_loop, . - hc_probe_known_loop
