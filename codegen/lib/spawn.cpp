// spawn.cpp: see spawn.hpp.
#include "spawn.hpp"

#include <cstring>
#include <stdexcept>

#include "can/linux/hc_spawn.h"

namespace hc {

namespace {
[[noreturn]] void fail(const std::string& what) { throw std::runtime_error("codegen/lib/spawn.cpp: " + what); }
}  // namespace

// The tree's one way to start a program (can/linux/hc_spawn.h), with its statuses as exceptions.
int run_process(const std::vector<std::string>& argv, const std::string& cwd, const std::string& out,
                const std::string& err) {
    if (argv.empty() || argv[0].empty()) fail("run_process: empty argv");
    std::vector<const char*> av;
    for (const std::string& a : argv) av.push_back(a.c_str());
    av.push_back(nullptr);
    const int rc = hc_spawn_wait_in(av.data(), cwd.empty() ? nullptr : cwd.c_str(),
                                    out.empty() ? "/dev/null" : out.c_str(), err.empty() ? "/dev/null" : err.c_str());
    if (rc < 0) fail("cannot start " + printable(argv[0]) + ": " + std::strerror(-rc));
    if (rc > 128) fail(printable(argv[0]) + " ended with status " + std::to_string(rc) + " (128 + N: killed by signal N)");
    return rc;
}

std::string printable(const std::string& text) {
    std::string s = text;
    for (char& c : s) {
        const unsigned char u = static_cast<unsigned char>(c);
        if (u < 0x20 || u > 0x7e || std::strchr("*\\\"'<>", c)) c = '_';
    }
    return s;
}

}  // namespace hc
