/* lcm2csv: LCM log -> CSV of the telemetry channels (see lcm_csv.h for the columns).
 *
 *   lcm2csv LOG OUTDIR        every known channel in LOG to OUTDIR/<CHANNEL>.csv
 *   lcm2csv -c CHANNEL LOG    one channel to stdout
 *   lcm2csv --stats LOG       per-channel events, missing seq numbers, restarts, rate
 *
 * Exit status 0 when the log is whole and every event of a known channel decoded (--stats: and
 * none is missing); 1 otherwise (messages on stderr: a file that is not an LCM log, a corrupted
 * sync word, a truncated last event, an event that does not decode); 2 on usage errors.
 * --help, --version: can/linux/hc_cli.h. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "hc_cli.h"
#include "lcm_csv.h"

static const char usage_text[] =
    "usage: lcm2csv LOG OUTDIR | lcm2csv -c CHANNEL LOG | lcm2csv --stats LOG\n"
    "  channels: HC_TRUTH HC_CONTROLLER HC_BUS\n";

static int usage(void) { return hc_cli_usage_error("lcm2csv", usage_text, NULL); }

int main(int argc, char **argv)
{
    int rc;
    if (hc_cli_info(argc, argv, "lcm2csv", usage_text)) return 0;
    if (argc == 3 && strcmp(argv[1], "--stats") == 0) {
        long long missing = hc_lcm_csv_stats(argv[2], stdout, stderr);
        return missing == 0 ? 0 : 1;
    }
    if (argc == 4 && strcmp(argv[1], "-c") == 0) {
        rc = hc_lcm_csv_convert(argv[3], argv[2], stdout, NULL, stderr);
        if (fflush(stdout) != 0) rc = -EIO;
    } else if (argc == 3 && argv[1][0] != '-') {
        if (mkdir(argv[2], 0777) != 0 && errno != EEXIST) {
            fprintf(stderr, "lcm2csv: %s: cannot create: %s\n", argv[2], strerror(errno));
            return 1;
        }
        rc = hc_lcm_csv_convert(argv[1], NULL, NULL, argv[2], stderr);
    } else {
        return usage();
    }
    if (rc == -EINVAL) return 2;
    return rc == 0 ? 0 : 1;
}
