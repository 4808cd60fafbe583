// text.hpp: the number formats of the pipeline's messages and reports (%.17g JSON numbers, null
// when not finite; %.6g for people, "inf" when not finite) and its one way to throw.
#pragma once

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

namespace hc::impl {

inline std::string num(double v) {
    if (!std::isfinite(v)) return "null";
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
}

inline std::string g6(double v) {
    if (!std::isfinite(v)) return "inf";
    char b[40];
    std::snprintf(b, sizeof b, "%.6g", v);
    return b;
}

inline std::string vec_json(const Eigen::VectorXd& v) {
    std::string s = "[";
    for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v(i));
    return s + "]";
}

// a matrix as a row-major JSON array of its rows: [[m00, m01], [m10, m11]]
inline std::string mat_json(const Eigen::MatrixXd& m) {
    std::string s = "[";
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
        s += r ? ", [" : "[";
        for (Eigen::Index c = 0; c < m.cols(); ++c) s += (c ? ", " : "") + num(m(r, c));
        s += "]";
    }
    return s + "]";
}

// Throws with the message a host tool gives: the file that refuses, then what (STYLE.md).
[[noreturn]] inline void fail_in(const char* file, const std::string& what) {
    throw std::runtime_error(std::string(file) + ": " + what);
}

}  // namespace hc::impl
