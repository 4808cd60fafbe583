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
    // Parses what text() writes (flat object only); throws naming path and the offset.
    static std::map<std::string, std::string> parse(const std::string &text, const std::string &path);

  private:
    std::vector<std::pair<std::string, std::string>> items_;  // key, JSON value text
};

}  // namespace hc::io
