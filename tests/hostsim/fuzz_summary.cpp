// fuzz_summary.cpp: libFuzzer target for the summary.json reader (hostsim/io/summary.hpp,
// FlatJson::parse and FlatJson::load; hiltable and faulttable read every run through it).
// Properties, checked with abort():
//  - nothing crashes, reads out of bounds or hits undefined behaviour (ASan/UBSan), nothing hangs;
//  - the only exception is std::runtime_error, naming the file and the offset;
//  - an accepted object holds no non-finite number (a bare value is null, true, false or a JSON
//    number that strtod reads as finite);
//  - what is accepted writes back (FlatJson::str) and parses again to the same keys and values
//    (for texts without control characters, which the writer escapes as \u00XX);
//  - the size bound: an input whose first byte is 0xFF is written, repeated, to a file of
//    kMaxSummaryBytes + 1 bytes, which load must refuse as too large without parsing it; the same
//    object padded to exactly kMaxSummaryBytes with blanks loads like the text itself.
#include <sys/mman.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <stdexcept>
#include <string>

#include "summary.hpp"

namespace {

using Map = std::map<std::string, std::string>;

[[noreturn]] void bad(const char *what, const std::string &detail) {
    std::fprintf(stderr, "fuzz_summary: property violated: %s: %s\n", what, detail.c_str());
    std::abort();
}

bool parses(const std::string &text, Map *out) {
    try {
        *out = hc::io::FlatJson::parse(text, "fuzz/summary.json");
        return true;
    } catch (const std::runtime_error &e) {
        if (std::string(e.what()).rfind("fuzz/summary.json: offset ", 0) != 0) bad("message names no file and offset", e.what());
        return false;
    } catch (const std::exception &e) {
        bad("an exception other than std::runtime_error", e.what());
    }
}

// A memfd of the given bytes, named by /proc/self/fd path; -1 when it cannot be made.
int memfile(const std::string &bytes, std::string *path) {
    const int fd = memfd_create("fuzz_summary", 0);
    if (fd < 0) return -1;
    size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t w = write(fd, bytes.data() + done, bytes.size() - done);
        if (w <= 0) {
            close(fd);
            return -1;
        }
        done += static_cast<size_t>(w);
    }
    *path = "/proc/self/fd/" + std::to_string(fd);
    return fd;
}

void size_bound(const std::string &text) {
    const size_t max = hc::io::FlatJson::kMaxSummaryBytes;
    std::string big;
    while (big.size() <= max) big += text.empty() ? std::string(" ") : text;
    big.resize(max + 1);
    std::string path;
    int fd = memfile(big, &path);
    if (fd < 0) return;
    try {
        hc::io::FlatJson::load(path);
        bad("a file over the bound was read", std::to_string(big.size()) + " bytes");
    } catch (const std::runtime_error &e) {
        if (std::string(e.what()).find("larger than") == std::string::npos) bad("over the bound, but another error", e.what());
    }
    close(fd);
    Map want;
    if (text.size() > max || !parses(text, &want)) return;
    std::string padded = text;
    padded.resize(max, ' ');
    fd = memfile(padded, &path);
    if (fd < 0) return;
    Map got;
    try {
        got = hc::io::FlatJson::load(path);
    } catch (const std::runtime_error &e) {
        bad("a file at the bound was refused", e.what());
    }
    close(fd);
    if (got != want) bad("load at the bound differs from parse", text);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    if (size > 0 && data[0] == 0xFF) {
        size_bound(std::string(reinterpret_cast<const char *>(data) + 1, size - 1));
        return 0;
    }
    const std::string text(reinterpret_cast<const char *>(data), size);
    Map m;
    if (!parses(text, &m)) return 0;
    bool control = false;
    for (const auto &[k, v] : m) {
        for (const std::string *s : {&k, &v})
            for (const char c : *s) control |= static_cast<unsigned char>(c) < 0x20;
        char *end = nullptr;
        const double d = std::strtod(v.c_str(), &end);
        if (!v.empty() && *end == '\0' && end != v.c_str() && !std::isfinite(d)) bad("a non-finite number accepted", k + " = " + v);
    }
    if (control) return 0;
    hc::io::FlatJson j;
    for (const auto &[k, v] : m) j.str(k, v);
    Map back;
    if (!parses(j.text(), &back) || back != m) bad("write and parse again differ", text);
    return 0;
}
