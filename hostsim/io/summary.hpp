// summary.hpp: hostsim's outputs of a run: timeseries.csv (one row per control step) and
// summary.json (a flat JSON object: the figures of the issue plus run facts), and the reader
// of that flat JSON used by the side-by-side table (hiltable).
#pragma once

#include <map>
#include <string>
#include <vector>

namespace hc::io {

// A flat JSON object: keys to numbers, strings or booleans, in insertion order.
class FlatJson {
  public:
    void num(const std::string &k, double v);
    void str(const std::string &k, const std::string &v);
    void boolean(const std::string &k, bool v);
    std::string text() const;  // numbers with %.9g, non-finite as null
    void write(const std::string &path) const;
    // Parses what text() writes (flat object only); throws naming path and the offset. A key
    // given twice is an error (the second would silently win), so is a value that is not a
    // JSON number, string, true, false or null (NaN, inf, -inf are not JSON).
    static std::map<std::string, std::string> parse(const std::string &text, const std::string &path);
    // Reads and parses a summary file: a regular file of at most kMaxSummaryBytes, read once.
    static std::map<std::string, std::string> load(const std::string &path);
    static constexpr size_t kMaxSummaryBytes = 1u << 20;  // a HIL summary is about 4 KiB

  private:
    std::vector<std::pair<std::string, std::string>> items_;  // key, JSON value text
};

}  // namespace hc::io
