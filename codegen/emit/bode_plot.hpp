// bode_plot.hpp: Bode figures as control engineers read them, for every frequency plot hinfgen
// writes: magnitude in dB over frequency in rad/s (log axis), the phase in degrees below it
// (unwrapped along the grid) for loops and compensators, and, for a loop curve given its
// margins (codegen/lib/margins.hpp), the margins marked: the 0 dB line and, at the phase
// crossover, an arrow from |L| up to 0 dB labelled with the gain margin; the -180 deg line
// (the multiple of 360 deg nearest the curve) and, at the gain crossover, an arrow from -180 deg to the
// phase labelled with the phase margin.
// Output: DIR/NAME.dat (column 1 w in rad/s, then per curve |h| in dB and, with phase, the
// phase in deg; non-finite values as NaN, read as missing) and the gnuplot script text for
// NAME.png, which names only NAME.dat and NAME.png (relative: run gnuplot in DIR) and the
// titles. Titles and legends go into the script between single quotes: callers pass text
// already through hc::printable, and single quotes are replaced by a space here.
#pragma once

#include <complex>
#include <string>
#include <vector>

#include "codegen/lib/margins.hpp"

namespace hc::plot {

struct BodeCurve {
    std::string legend;
    std::vector<std::complex<double>> h;  // one value per frequency
    std::string style = "lw 2";           // gnuplot line style (dash type, width)
    const Margins* margins = nullptr;     // marked on this curve when set (a loop)
};

struct BodeFigure {
    std::string name;       // NAME.dat, NAME.png
    std::string header;     // comment lines ("# ...\n") put first in the .dat and the script
    std::string title;
    std::string magnitude;  // y label of the magnitude panel, e.g. "|L| (dB)"
    bool phase = true;      // false: magnitude only (sensitivities)
    double nyquist_rad_s = 0;  // > 0: a dashed vertical line at pi / ts, labelled
    int width = 900, height = 800;
};

// Writes DIR/NAME.dat and returns the script. Throws std::invalid_argument if a curve's length
// differs from w's.
std::string write_bode(const std::string& dir, const BodeFigure& fig, const std::vector<double>& w_rad_s,
                       const std::vector<BodeCurve>& curves);

// n log-spaced frequencies from lo to hi (rad/s), both included.
std::vector<double> log_grid(double lo_rad_s, double hi_rad_s, int n);

}  // namespace hc::plot
