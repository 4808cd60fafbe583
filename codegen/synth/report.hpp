// report.hpp: report.json as an ordered list of keys; numbers written with %.17g so they
// round-trip; a non-finite number is an error (throws), never written. Complex values are
// [re, im]. Stages add keys in order; write() emits one JSON object.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "linalg.hpp"

namespace hc {

class Report {
  public:
    void number(const std::string& key, double v);
    void integer(const std::string& key, long long v);
    void boolean(const std::string& key, bool v);
    void string(const std::string& key, const std::string& v);
    void vector(const std::string& key, const Vec& v);
    void matrix(const std::string& key, const Mat& m);
    void complex_vector(const std::string& key, const CVec& v);
    void raw(const std::string& key, const std::string& json);  // caller-formatted JSON value
    std::string json() const;
    void write(const std::string& path) const;

    static std::string num(double v);  // %.17g, throws on NaN/inf
    static std::string quote(const std::string& s);

  private:
    void put(const std::string& key, std::string value);
    std::vector<std::pair<std::string, std::string>> items_;
};

}  // namespace hc
