// toml_checked.hpp: toml++ included so that a violated internal check of its parser is an
// exception (hc::TomlInternalError), never an abort or undefined behaviour. toml++ 3.3 (Debian
// 12's libtomlplusplus-dev) checks its parser's invariants with TOML_ASSERT / TOML_ASSERT_ASSUME;
// some malformed inputs violate them (found by tests/codegen/fuzz_spec.cpp: an assertion in
// parse_value on a value that starts with a terminator inside an inline table's array, and in
// parse_key on a table header without a key, see toml_precheck.hpp). With assert() they abort the
// process; under NDEBUG (the packaged shared library) they are __builtin_assume, i.e. undefined
// behaviour. Here they throw, and the readers turn that into their "TOML syntax error".
//
// Include this instead of <toml++/toml.h> everywhere (every translation unit that uses toml++
// must see the same TOML_ASSERT), and compile toml++ header-only (TOML_HEADER_ONLY=1, never the
// shared library, whose code keeps the assumptions).
#pragma once

#include <stdexcept>
#include <string>

namespace hc {

struct TomlInternalError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

[[noreturn]] inline void toml_internal_error(const char* expr) {
    throw TomlInternalError(std::string("the TOML parser's internal check '") + expr +
                            "' failed (malformed TOML that toml++ 3.3 does not report otherwise)");
}

}  // namespace hc

#if defined(TOML_ASSERT) || defined(TOML_ASSERT_ASSUME)
#error "toml_checked.hpp must be included before any toml++ header"
#endif
#if defined(TOML_HEADER_ONLY) && !TOML_HEADER_ONLY
#error "toml_checked.hpp needs toml++ header-only (-DTOML_HEADER_ONLY=1): the shared library keeps its own checks"
#endif
#pragma push_macro("NDEBUG")
#undef NDEBUG  // under NDEBUG toml++ replaces TOML_ASSERT by nothing and TOML_ASSERT_ASSUME by an assumption
#define TOML_ASSERT(expr) ((expr) ? static_cast<void>(0) : ::hc::toml_internal_error(#expr))
#include <toml++/toml.h>
#pragma pop_macro("NDEBUG")
