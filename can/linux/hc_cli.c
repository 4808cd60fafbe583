/* hc_cli.c: see hc_cli.h. */
#include "hc_cli.h"

#include <string.h>

#include "hc_version.h" /* generated: $(BUILD)/gen/version/hc_version.h */

const char *hc_cli_version(void) { return HC_VERSION; }

int hc_cli_info(int argc, char **argv, const char *tool, const char *usage)
{
    int i;
    for (i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--") == 0) {
            break;
        }
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            fputs(usage, stdout);
            return 1;
        }
        if (strcmp(argv[i], "--version") == 0) {
            printf("%s %s\n", tool, HC_VERSION);
            return 1;
        }
    }
    return 0;
}

int hc_cli_usage_error(const char *tool, const char *usage, const char *message)
{
    if (message) {
        fprintf(stderr, "%s: %s\n", tool, message);
    }
    fputs(usage, stderr);
    return HC_CLI_USAGE_EXIT;
}
