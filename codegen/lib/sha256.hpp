// sha256.hpp: FIPS 180-4 SHA-256 of a byte string, as 64 lower-case hex digits: the hash of a
// spec's text in the banners of generated files and in report.json (spec_sha256).
#pragma once

#include <string>

namespace hc {

std::string sha256_hex(const std::string& bytes);

}  // namespace hc
