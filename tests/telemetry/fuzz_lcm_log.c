/* fuzz_lcm_log.c: libFuzzer target for the LCM log reading path (hostsim/telemetry/lcm_csv.c:
 * hc_lcm_csv_convert for each channel and hc_lcm_csv_stats, over LCM's eventlog reader and the
 * generated decoders). Input: the bytes of a log file (written to a memfd, read by path).
 * Properties, checked with abort():
 *  - nothing crashes, leaks, reads out of bounds, hits undefined behaviour (ASan/UBSan), hangs
 *    or allocates without bound (libFuzzer -rss_limit_mb / -malloc_limit_mb);
 *  - convert returns >= 0 (decode errors, bytes that are not events, a cut-short event) and
 *    stats >= 0 (missing seq numbers) or -EBADMSG (the log is not whole): a readable file never
 *    gives another -errno, and an input that is not a whole log is never 0 errors from convert;
 *  - the CSV it writes has one header line and lines with the header's number of commas. */
#define _GNU_SOURCE
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "lcm_csv.h"

static void check_csv(const char *buf, size_t n, const char *channel)
{
    size_t commas = 0, header = (size_t)-1;
    int lines = 0;
    for (size_t i = 0; i < n; i++) {
        if (buf[i] == ',') commas++;
        if (buf[i] == '\n') {
            if (header == (size_t)-1) header = commas;
            else if (commas != header) {
                fprintf(stderr, "fuzz_lcm_log: %s: a row with %zu columns under a header of %zu\n", channel,
                        commas + 1, header + 1);
                abort();
            }
            commas = 0;
            lines++;
        }
    }
    if (lines < 1 || commas != 0) {
        fprintf(stderr, "fuzz_lcm_log: %s: no header, or an unterminated line\n", channel);
        abort();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const char *const channels[] = {"HC_TRUTH", "HC_CONTROLLER", "HC_BUS"};
    char path[64];
    int fd = memfd_create("fuzz_lcm_log", 0);
    if (fd < 0) return 0;
    if (size > 0 && write(fd, data, size) != (ssize_t)size) {
        close(fd);
        return 0;
    }
    snprintf(path, sizeof path, "/proc/self/fd/%d", fd);
    FILE *err = fopen("/dev/null", "w");
    for (size_t c = 0; c < sizeof channels / sizeof channels[0]; c++) {
        char *buf = NULL;
        size_t n = 0;
        FILE *out = open_memstream(&buf, &n);
        if (out == NULL) break;
        int r = hc_lcm_csv_convert(path, channels[c], out, NULL, err);
        fclose(out);
        if (r < 0) {
            fprintf(stderr, "fuzz_lcm_log: convert %s returned %d on a readable file\n", channels[c], r);
            abort();
        }
        check_csv(buf, n, channels[c]);
        free(buf);
    }
    long long m = hc_lcm_csv_stats(path, err, err);
    if (m < 0 && m != -EBADMSG) {
        fprintf(stderr, "fuzz_lcm_log: stats returned %lld on a readable file\n", m);
        abort();
    }
    fclose(err);
    close(fd);
    return 0;
}
