// Tests for the scenario reader (hostsim/sim/scenario.cpp) on hostile input, found while fuzzing
// it (tests/hostsim/fuzz_scenario.cpp): a `base` that is not a regular file is an error naming the
// file, at once (before the fix, /dev/zero was read until memory ran out and a FIFO blocked).
#include <gtest/gtest.h>

#include <chrono>
#include <stdexcept>
#include <string>

#include "scenario.hpp"

namespace {
std::string error_of(const std::string& text) {
    try {
        hc::sim::parse_scenario(text, "tests/hostsim/x.toml");
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    return "";
}
}  // namespace

TEST(ScenarioInput, BaseThatIsADeviceIsRejectedAtOnce) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::string m = error_of("base = \"/dev/zero\"\nname = \"x\"\n");
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(m, "/dev/zero: cannot open scenario file (not a regular file)");
    EXPECT_LT(s, 1.0) << "took " << s << " s";
}

TEST(ScenarioInput, BaseThatIsAFolderIsRejected) {
    EXPECT_EQ(error_of("base = \"/\"\nname = \"x\"\n"), "/: cannot open scenario file (not a regular file)");
    EXPECT_EQ(error_of("base = \"../hostsim\"\n"), "tests/hostsim/../hostsim: cannot open scenario file (not a regular file)");
}

TEST(ScenarioInput, MissingBaseNamesIt) {
    EXPECT_EQ(error_of("base = \"no_such.toml\"\n"), "tests/hostsim/no_such.toml: cannot open scenario file (No such file or directory)");
}

// Found by the fuzzer: toml++ 3.3 aborts on a NUL after '[' and reaches __builtin_unreachable for
// U+023C where it looks for whitespace; both are syntax errors before toml++ sees the text.
TEST(ScenarioInput, ControlAndNonAsciiBytesAreSyntaxErrors) {
    EXPECT_EQ(error_of(std::string("name = \"x\"\n[\0", 13)),
              "tests/hostsim/x.toml:2: TOML syntax error: byte 0x00 at column 2: scenario files are ASCII text (tab, "
              "newline, printable characters)");
    EXPECT_EQ(error_of("name\xc8\xbc = \"x\"\n"),
              "tests/hostsim/x.toml:1: TOML syntax error: byte 0xC8 at column 5: scenario files are ASCII text (tab, "
              "newline, printable characters)");
}
