// hc_cli11.hpp: CLI11 parsing with the tree's command-line conventions (can/linux/hc_cli.h):
// --help on stdout with exit 0, --version, and exit status 2 for every usage error (CLI11's own
// codes 105..114 never reach the shell).
//
//     CLI::App app{"tool: what it does"};
//     ...options...
//     if (const int rc = hc::cli::parse(app, "tool", argc, argv); rc >= 0) return rc;
#pragma once

#include <CLI/CLI.hpp>

#include <string>

extern "C" {
#include "hc_cli.h"
}

namespace hc::cli {

// -1: parsed, go on; otherwise the exit status (0 after --help/--version, 2 on a usage error).
// CLI11 prints help and the version to stdout, errors to stderr.
inline int parse(CLI::App &app, const char *tool, int argc, char **argv) {
    app.name(tool);
    app.set_version_flag("--version", std::string(tool) + " " + hc_cli_version());
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError &e) {
        const int rc = app.exit(e);
        return rc == 0 ? 0 : HC_CLI_USAGE_EXIT;
    }
    return -1;
}

}  // namespace hc::cli
