// summary.cpp: see summary.hpp.
#include "summary.hpp"

#include "../../codegen/lib/json_text.hpp"  // shared with hinfgen's report.json

extern "C" {
#include "hc_input.h"
}

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <cerrno>
#include <stdexcept>

namespace hc::io {

void FlatJson::num(const std::string &k, double v) {
    items_.emplace_back(k, std::isfinite(v) ? hc::json_number(v, 9) : std::string("null"));
}
void FlatJson::str(const std::string &k, const std::string &v) { items_.emplace_back(k, json_quote(v)); }
void FlatJson::boolean(const std::string &k, bool v) { items_.emplace_back(k, v ? "true" : "false"); }

std::string FlatJson::text() const {
    std::string o = "{\n";
    for (size_t i = 0; i < items_.size(); ++i) {
        o += "  " + json_quote(items_[i].first) + ": " + items_[i].second;
        o += i + 1 < items_.size() ? ",\n" : "\n";
    }
    return o + "}\n";
}

void FlatJson::write(const std::string &path) const {
    std::ofstream out(path);
    out << text();
    if (!out) throw std::runtime_error(path + ": cannot write");
}

namespace {
// JSON's number grammar: -?(0|[1-9][0-9]*)(.[0-9]+)?([eE][+-]?[0-9]+)?, and finite as a double.
bool json_number_text(const std::string &v) {
    size_t i = 0;
    auto digits = [&] {
        const size_t b = i;
        while (i < v.size() && std::isdigit(static_cast<unsigned char>(v[i]))) ++i;
        return i > b;
    };
    if (i < v.size() && v[i] == '-') ++i;
    if (i < v.size() && v[i] == '0') ++i;
    else if (!digits()) return false;
    if (i < v.size() && v[i] == '.') {
        ++i;
        if (!digits()) return false;
    }
    if (i < v.size() && (v[i] == 'e' || v[i] == 'E')) {
        ++i;
        if (i < v.size() && (v[i] == '+' || v[i] == '-')) ++i;
        if (!digits()) return false;
    }
    return i == v.size() && std::isfinite(std::strtod(v.c_str(), nullptr));
}
}  // namespace

std::map<std::string, std::string> FlatJson::load(const std::string &path) {
    char *text = nullptr;
    size_t len = 0;
    const int rc = hc_input_read(path.c_str(), kMaxSummaryBytes, &text, &len);
    if (rc < 0) {
        if (rc == -EFBIG) throw std::runtime_error(path + ": larger than " + std::to_string(kMaxSummaryBytes) + " bytes: not a summary");
        throw std::runtime_error(path + ": cannot open: " + hc_input_strerror(rc));
    }
    const std::string t(text, len);
    std::free(text);
    if (t.find('\0') != std::string::npos) throw std::runtime_error(path + ": holds a NUL byte: not a summary");
    return parse(t, path);
}

std::map<std::string, std::string> FlatJson::parse(const std::string &t, const std::string &path) {
    std::map<std::string, std::string> m;
    size_t i = 0;
    auto fail = [&](const char *what) {
        std::ostringstream os;
        os << path << ": offset " << i << ": " << what;
        throw std::runtime_error(os.str());
    };
    auto ws = [&] { while (i < t.size() && std::isspace(static_cast<unsigned char>(t[i]))) ++i; };
    auto string = [&] {
        if (t[i] != '"') fail("expected a string");
        std::string s;
        for (++i; i < t.size() && t[i] != '"'; ++i) {
            if (t[i] == '\\' && i + 1 < t.size()) ++i;
            s += t[i];
        }
        if (i >= t.size()) fail("unterminated string");
        ++i;
        return s;
    };
    ws();
    if (i >= t.size() || t[i] != '{') fail("expected '{'");
    ++i;
    for (;;) {
        ws();
        if (i < t.size() && t[i] == '}') break;
        const std::string k = string();
        ws();
        if (i >= t.size() || t[i] != ':') fail("expected ':'");
        ++i;
        ws();
        std::string v;
        const size_t at = i;
        if (i < t.size() && t[i] == '"') {
            v = string();
        } else {
            while (i < t.size() && t[i] != ',' && t[i] != '}' && !std::isspace(static_cast<unsigned char>(t[i]))) v += t[i++];
            if (v.empty()) fail("expected a value");
            if (v != "null" && v != "true" && v != "false" && !json_number_text(v)) {
                i = at;
                fail(("'" + k + "': '" + v + "' is not a JSON value (number, string, true, false, null)").c_str());
            }
        }
        if (!m.emplace(k, v).second) {
            i = at;
            fail(("key '" + k + "' given twice").c_str());
        }
        ws();
        if (i < t.size() && t[i] == ',') {
            ++i;
            continue;
        }
        if (i < t.size() && t[i] == '}') break;
        fail("expected ',' or '}'");
    }
    ++i;
    ws();
    if (i < t.size()) fail("text after the closing '}'");
    return m;
}

}  // namespace hc::io
