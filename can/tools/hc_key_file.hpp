// hc_key_file.hpp: reads the operator-command key file (HC_KEY_FILE: exactly 16 raw bytes, the
// AES-128 key of can/proto/hc_can_secoc.h) for the host tools that sign commands (hostsim,
// hccmd). Throws std::runtime_error naming the file and the condition; never prints the key.
#pragma once

#include <array>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

extern "C" {
#include "hc_input.h"
}

namespace hc::can {

// A regular file only (can/linux/hc_input.h): a FIFO given as the key would block the tool.
inline std::array<uint8_t, 16> read_key_file(const std::string &path) {
    std::FILE *f = nullptr;
    const int rc = hc_input_fopen(path.c_str(), &f);
    if (rc < 0)
        throw std::runtime_error("key file '" + path + "': cannot open (" + hc_input_strerror(rc) +
                                 "); it is HC_KEY_FILE, made by `make` as build/keys/hc_cmac.key");
    std::array<uint8_t, 16> key{};
    uint8_t extra;
    const size_t n = std::fread(key.data(), 1, key.size(), f);
    const size_t more = std::fread(&extra, 1, 1, f);
    std::fclose(f);
    if (n != key.size() || more != 0) {
        key.fill(0);
        throw std::runtime_error("key file '" + path + "': " +
                                 (n != key.size() ? "shorter than" : "longer than") +
                                 " 16 bytes (an AES-128 key is exactly 16 raw bytes)");
    }
    return key;
}

}  // namespace hc::can
