// Tests for codegen/emit/bode_plot: the data file holds 20 log10 |h| and the phase unwrapped
// along the grid (checked against the closed forms of k / (s + 1)^3, whose phase passes -180
// and -270 deg), the script marks the margins margins.hpp computes with their values, and no
// text reaches gnuplot with a quote that would end its string.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "codegen/emit/bode_plot.hpp"
#include "codegen/emit/emit.hpp"

using namespace hc;
using Eigen::MatrixXd;
using Eigen::MatrixXcd;

namespace {

std::string tmpdir(const std::string& name) {
    const std::string d = (std::filesystem::temp_directory_path() / ("hc_test_bode_" + name)).string();
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
}

}  // namespace

TEST(BodePlot, DataIsDecibelsAndUnwrappedPhaseOfTheClosedForm) {
    const double k = 4.0;
    const std::complex<double> j(0.0, 1.0);
    const std::vector<double> w = plot::log_grid(1e-2, 1e3, 401);
    plot::BodeCurve c{"L", {}, "lw 2"};
    for (double x : w) c.h.push_back(k / std::pow(j * x + 1.0, 3));
    const Margins m = loop_margins([&](double x) { return k / std::pow(j * x + 1.0, 3); }, 1e-2, 1e3);
    c.margins = &m;
    plot::BodeFigure f;
    f.name = "triple_lag";
    f.title = "it's a test";
    f.magnitude = "|L| (dB)";
    const std::string dir = tmpdir("closed_form");
    const std::string gp = plot::write_bode(dir, f, w, {c});
    std::ifstream in(dir + "/triple_lag.dat");
    std::string line;
    size_t rows = 0;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream ss(line);
        double x, db, ph;
        ASSERT_TRUE(ss >> x >> db >> ph) << line;
        EXPECT_NEAR(db, 20 * std::log10(k) - 60 * std::log10(std::hypot(1.0, x)), 1e-6) << "w " << x;
        EXPECT_NEAR(ph, -3 * std::atan(x) * 180 / M_PI, 1e-6) << "w " << x;  // down to -270, no wrap
        ++rows;
    }
    EXPECT_EQ(rows, w.size());
    // k = 4: GM = 20 log10(8/4) = 6.02 dB at sqrt(3) rad/s; the arrow runs from -GM to 0 dB there
    EXPECT_NE(gp.find("'GM 6.02 dB at 1.732 rad/s'"), std::string::npos) << gp;
    EXPECT_NE(gp.find("from 1.73205, -6.0206 to 1.73205, 0 heads"), std::string::npos) << gp;
    const double wc = std::sqrt(std::pow(k, 2.0 / 3.0) - 1), pm = 180.0 - 3 * std::atan(wc) * 180 / M_PI;
    char want[64];
    std::snprintf(want, sizeof want, "'PM %.3g deg at %.4g rad/s'", pm, wc);
    EXPECT_NE(gp.find(want), std::string::npos) << want << "\n" << gp;
    // the phase arrow starts on -180 deg (the branch of this curve)
    EXPECT_NE(gp.find(", -180 to "), std::string::npos);
    // the title's quote cannot end gnuplot's string
    EXPECT_NE(gp.find("'it s a test'"), std::string::npos);
    EXPECT_EQ(gp.find("it's"), std::string::npos);
    EXPECT_NE(gp.find("set output 'triple_lag.png'"), std::string::npos);
    std::filesystem::remove_all(dir);
}

TEST(BodePlot, MagnitudeOnlyHasNoPhaseColumnAndWrongLengthThrows) {
    const std::vector<double> w = plot::log_grid(1.0, 10.0, 3);
    plot::BodeFigure f;
    f.name = "mag";
    f.phase = false;
    const std::string dir = tmpdir("mag");
    plot::BodeCurve c{"S", {0.1, 1.0, 10.0}, "lw 2"};
    const std::string gp = plot::write_bode(dir, f, w, {c});
    EXPECT_EQ(gp.find("phase"), std::string::npos);
    std::ifstream in(dir + "/mag.dat");
    std::string line;
    std::vector<std::string> rows;
    while (std::getline(in, line))
        if (!line.empty() && line[0] != '#') rows.push_back(line);
    ASSERT_EQ(rows.size(), 3u);
    EXPECT_EQ(rows[0], "1 -20");
    EXPECT_EQ(rows[2], "10 20");
    plot::BodeCurve bad{"short", {1.0}, "lw 2"};
    EXPECT_THROW(plot::write_bode(dir, f, w, {bad}), std::invalid_argument);
    std::filesystem::remove_all(dir);
}
