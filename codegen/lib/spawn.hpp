// spawn.hpp: child processes without a shell, and path text made safe for comments.
//
//   run_process(argv, cwd, out, err)  can/linux/hc_spawn's posix_spawnp of argv[0] with argv as given (no shell ever
//                                     parses a path or a name), in directory cwd (empty: the
//                                     caller's), stdout/stderr to the files out/err (empty:
//                                     /dev/null), stdin from /dev/null. Returns the exit status
//                                     (0..128); throws std::runtime_error naming argv[0] when the
//                                     child cannot be started or is killed by a signal.
//   printable(text)                   text with every byte outside printable ASCII and each of
//                                     * \\ " ' < > replaced by '_': safe inside a C block comment
//                                     (no "*/"), a '#' comment line (no newline), an HTML comment,
//                                     a quoted gnuplot string and a JSON string.
#pragma once

#include <string>
#include <vector>

namespace hc {

int run_process(const std::vector<std::string>& argv, const std::string& cwd = std::string(),
                const std::string& out = std::string(), const std::string& err = std::string());

std::string printable(const std::string& text);

}  // namespace hc
