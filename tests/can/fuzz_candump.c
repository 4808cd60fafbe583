/* fuzz_candump.c: libFuzzer target for the candump line parser. Properties, checked with
 * abort(): no crash or out-of-bounds access (ASan/UBSan); the parser returns only 0, 1,
 * -EINVAL, -ENOTSUP or -EPROTONOSUPPORT (CAN FD); a parsed record formats back into a line that parses to the same record
 * (the format is canonical: uppercase hex, 10-digit seconds). */
#include <errno.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "hc_candump.h"

int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n)
{
    hc_candump_rec r, r2;
    char line[HC_CANDUMP_LINE_MAX];
    int res = hc_candump_parse((const char *)d, n, &r), len;
    if (res != 0 && res != 1 && res != -EINVAL && res != -ENOTSUP &&
        res != -EPROTONOSUPPORT) {
        abort();
    }
    if (res != 0) {
        return 0;
    }
    len = hc_candump_format(line, sizeof line, r.t_ns, r.ifname, &r.frame);
    if (len <= 0) {
        abort();
    }
    if (hc_candump_parse(line, (size_t)len, &r2) != 0 || r2.t_ns != r.t_ns ||
        strcmp(r2.ifname, r.ifname) != 0 || r2.frame.id != r.frame.id ||
        r2.frame.len != r.frame.len || memcmp(r2.frame.data, r.frame.data, r.frame.len) != 0) {
        abort();
    }
    return 0;
}
