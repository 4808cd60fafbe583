/* probe.h: instruction-count markers for the QEMU self-test.
 *
 * hc_probe(tag) jumps to the tag's own `bx lr` at hc_probe_table + 2 * tag (probe.S). The
 * insncount plugin (insncount.c) counts every executed guest instruction and notes the count
 * whenever one of the table's instructions runs, so a region between hc_probe(2r) and
 * hc_probe(2r + 1) is measured as (count at close - count at open). The markers' own cost
 * (a constant: the call sequence of the closing marker) is measured by an empty region and
 * subtracted by the report script; loops of known length check the whole chain.
 * Only the self-test image links probes.
 */
#ifndef HC_PROBE_H
#define HC_PROBE_H

#define HC_PROBE_ENTRIES 32   /* 16 regions; keep in step with the .rept in probe.S */

void hc_probe(unsigned tag);

/* Runs exactly 3 * n + 2 instructions (n >= 1): the known loop the counter is checked with. */
void hc_probe_known_loop(unsigned n);

#endif
