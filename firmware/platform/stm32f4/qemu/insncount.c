/* insncount.c: a QEMU TCG plugin that counts executed guest instructions between markers.
 *
 *   qemu-system-arm ... -plugin insncount.so,table=0xADDR,entries=32,out=FILE
 *
 * Every translated instruction gets an inline "count += 1" (exact: no per-TB estimate, so a
 * TB left early still counts right). Instructions at table + 2 * tag (the `bx lr` entries of
 * probe.S, tag < entries) also get a callback that records the count: tag 2r opens region r,
 * tag 2r + 1 closes it and adds (count at close - count at open) to the region's statistics.
 * At exit it writes one line per region that was closed at least once:
 *   region R calls N total T min A max B
 * and a last line "insns TOTAL". Single vCPU only (the netduinoplus2 has one core).
 * Written against QEMU's documented plugin API, version 1 (QEMU 7.2); see qemu_plugin_api.h.
 */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qemu_plugin_api.h"

QEMU_PLUGIN_EXPORT int qemu_plugin_version = QEMU_PLUGIN_VERSION;

#define MAX_ENTRIES 64

typedef struct region {
    uint64_t open_at;
    int open;
    uint64_t calls, total, min, max;
} region;

static uint64_t g_count;
static uint64_t g_table;
static unsigned g_entries;
static char g_out[1024];
static region g_regions[MAX_ENTRIES / 2];
static unsigned g_unpaired;   /* closes without an open */

static void on_probe(unsigned int vcpu_index, void *userdata)
{
    (void)vcpu_index;
    const unsigned tag = (unsigned)(uintptr_t)userdata;
    region *r = &g_regions[tag / 2];
    if ((tag & 1u) == 0) {
        r->open_at = g_count;
        r->open = 1;
        return;
    }
    if (!r->open) {
        ++g_unpaired;
        return;
    }
    const uint64_t d = g_count - r->open_at;
    r->open = 0;
    if (r->calls == 0 || d < r->min) r->min = d;
    if (d > r->max) r->max = d;
    r->total += d;
    ++r->calls;
}

static void on_tb_trans(qemu_plugin_id_t id, struct qemu_plugin_tb *tb)
{
    (void)id;
    const size_t n = qemu_plugin_tb_n_insns(tb);
    for (size_t i = 0; i < n; ++i) {
        struct qemu_plugin_insn *insn = qemu_plugin_tb_get_insn(tb, i);
        qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64, &g_count, 1);
        const uint64_t va = qemu_plugin_insn_vaddr(insn);
        if (g_entries && va >= g_table && va < g_table + 2u * g_entries && ((va - g_table) & 1u) == 0) {
            const uintptr_t tag = (uintptr_t)((va - g_table) / 2u);
            qemu_plugin_register_vcpu_insn_exec_cb(insn, on_probe, QEMU_PLUGIN_CB_NO_REGS, (void *)tag);
        }
    }
}

static void on_plugin_exit(qemu_plugin_id_t id, void *userdata)
{
    (void)id;
    (void)userdata;
    FILE *f = g_out[0] ? fopen(g_out, "w") : NULL;
    char line[160];
    for (unsigned r = 0; r < g_entries / 2; ++r) {
        const region *g = &g_regions[r];
        if (g->calls == 0) continue;
        snprintf(line, sizeof line, "region %u calls %" PRIu64 " total %" PRIu64 " min %" PRIu64
                 " max %" PRIu64 "\n", r, g->calls, g->total, g->min, g->max);
        if (f) fputs(line, f); else qemu_plugin_outs(line);
    }
    snprintf(line, sizeof line, "unpaired %u\ninsns %" PRIu64 "\n", g_unpaired, g_count);
    if (f) fputs(line, f); else qemu_plugin_outs(line);
    if (f) fclose(f);
}

QEMU_PLUGIN_EXPORT int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t *info,
                                           int argc, char **argv)
{
    if (info->system_emulation && info->system.smp_vcpus != 1) {
        fprintf(stderr, "insncount: needs exactly one vCPU, got %d\n", info->system.smp_vcpus);
        return -1;
    }
    for (int i = 0; i < argc; ++i) {
        const char *a = argv[i];
        if (strncmp(a, "table=", 6) == 0) {
            g_table = strtoull(a + 6, NULL, 0);
        } else if (strncmp(a, "entries=", 8) == 0) {
            g_entries = (unsigned)strtoul(a + 8, NULL, 0);
        } else if (strncmp(a, "out=", 4) == 0) {
            snprintf(g_out, sizeof g_out, "%s", a + 4);
        } else {
            fprintf(stderr, "insncount: unknown argument '%s' (want table=, entries=, out=)\n", a);
            return -1;
        }
    }
    if (g_entries > MAX_ENTRIES || (g_entries & 1u)) {
        fprintf(stderr, "insncount: entries=%u must be even and <= %d\n", g_entries, MAX_ENTRIES);
        return -1;
    }
    g_table &= ~(uint64_t)1;   /* a Thumb symbol's value has bit 0 set */
    qemu_plugin_register_vcpu_tb_trans_cb(id, on_tb_trans);
    qemu_plugin_register_atexit_cb(id, on_plugin_exit, NULL);
    return 0;
}
