// hiltable: the side-by-side table of HIL runs, and the acceptance checks.
//   hiltable SUMMARY.json...          one column per run (scenario / design), one row per figure
//   hiltable --get KEY SUMMARY.json   print one value
//   hiltable --check SUMMARY.json...  check each run against the figures; exit 1 if any
//                                     fails. On the default surface (1e5 N/m): no bounce after
//                                     first contact, overshoot <= 25 %, settling <= 0.5 s,
//                                     |ss error - predicted| <= max(5 % of predicted, 0.05 N);
//                                     on any surface: stable (settled into the 2 % band), and
//                                     in every run no deadline miss, lost frame or CRC error
//                                     (and, in hilsim's summaries, no refused command and no
//                                     latched controller fault).
// Exit status: 0, 1 when a check fails or a summary cannot be read (not a regular file, over
// 1 MiB, not the flat JSON hostsim writes, a key twice, a value that is not JSON such as -inf),
// 2 on usage errors; --help, --version (can/linux/hc_cli.h).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "summary.hpp"

extern "C" {
#include "hc_cli.h"
}

namespace {

using Summary = std::map<std::string, std::string>;

const char usage_text[] =
    "usage: hiltable SUMMARY.json...          side-by-side table of runs\n"
    "       hiltable --check SUMMARY.json...  the acceptance checks; exit 1 if any fails\n"
    "       hiltable --get KEY SUMMARY.json   print one value\n";

struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

Summary load(const std::string &path) { return hc::io::FlatJson::load(path); }

double num(const Summary &s, const std::string &k, const std::string &path) {
    auto it = s.find(k);
    if (it == s.end()) throw std::runtime_error(path + ": no key '" + k + "'");
    if (it->second == "null") return NAN;
    char *end = nullptr;
    const double v = std::strtod(it->second.c_str(), &end);
    if (end == it->second.c_str() || *end) throw std::runtime_error(path + ": '" + k + "' is not a number");
    return v;
}

std::string str(const Summary &s, const std::string &k) {
    auto it = s.find(k);
    return it == s.end() ? "?" : it->second;
}

int table(const std::vector<std::string> &files) {
    struct Row { const char *key, *label, *fmt; double scale; };
    const Row rows[] = {
        {"stiffness_n_per_m", "surface stiffness [N/m]", "%.0e", 1},
        {"contact_time_s", "contact time [s]", "%.4f", 1},
        {"bounces_after_first_contact", "bounces after first contact", "%.0f", 1},
        {"impact_peak_force_n", "impact peak |f_z| [N]", "%.2f", 1},
        {"force_final_n", "final |f_z| in the hold [N]", "%.3f", 1},
        {"force_overshoot_rel", "force overshoot [%]", "%.1f", 100},
        {"force_settling_time_s", "force settling (2 %) [s]", "%.3f", 1},
        {"force_ss_error_n", "force ss error f_d - f_s [N]", "%.4f", 1},
        {"predicted_force_ss_error_n", "predicted by eq 8 [N]", "%.4f", 1},
        {"x_tracking_rms_m", "x tracking rms, slide [mm]", "%.3f", 1000},
        {"max_penetration_m", "max penetration [um]", "%.1f", 1e6},
        {"frames_sent", "frames sent", "%.0f", 1},
        {"frames_lost", "frames lost", "%.0f", 1},
        {"crc_errors", "CRC errors", "%.0f", 1},
        {"deadline_misses", "deadline misses", "%.0f", 1},
        {"wall_time_s", "wall time [s]", "%.1f", 1},
    };
    std::vector<Summary> s;
    for (const auto &f : files) s.push_back(load(f));
    const int w0 = 30, w = 22;
    std::printf("%-*s", w0, "run");
    for (const auto &x : s) std::printf(" %*s", w, str(x, "scenario").c_str());
    std::printf("\n%-*s", w0, "design");
    for (const auto &x : s) std::printf(" %*s", w, str(x, "design").c_str());
    std::printf("\n%-*s", w0, "controller");
    for (const auto &x : s) std::printf(" %*s", w, str(x, "controller").c_str());
    std::printf("\n");
    for (const Row &r : rows) {
        std::printf("%-*s", w0, r.label);
        for (size_t i = 0; i < s.size(); ++i) {
            const double v = num(s[i], r.key, files[i]) * r.scale;
            char b[64];
            if (std::isnan(v)) std::snprintf(b, sizeof b, "n/a");
            else std::snprintf(b, sizeof b, r.fmt, v);
            std::printf(" %*s", w, b);
        }
        std::printf("\n");
    }
    return 0;
}

int check(const std::vector<std::string> &files) {
    int failed = 0;
    for (const auto &f : files) {
        const Summary s = load(f);
        const std::string name = str(s, "scenario") + "/" + str(s, "design");
        auto report = [&](bool ok, const std::string &what, const std::string &detail) {
            std::printf("%s %s: %s (%s)\n", ok ? "PASS" : "FAIL", name.c_str(), what.c_str(), detail.c_str());
            failed += ok ? 0 : 1;
        };
        char b[200];
        const double k = num(s, "stiffness_n_per_m", f);
        const double settle = num(s, "force_settling_time_s", f);
        const double tc = num(s, "contact_time_s", f);
        std::snprintf(b, sizeof b, "contact at %.4f s", tc);
        report(tc >= 0.0, "contact made", b);
        std::snprintf(b, sizeof b, "settling %.3f s", settle);
        report(settle >= 0.0, "stable: force settles into the 2 % band", b);
        for (const char *key : {"deadline_misses", "frames_lost", "crc_errors"}) {
            const double v = num(s, key, f);
            std::snprintf(b, sizeof b, "%s = %.0f", key, v);
            report(v == 0.0, std::string("no ") + key, b);
        }
        // hilsim's runs (in process, no bus) record what the bus would have shown instead
        for (const char *key : {"commands_rejected", "controller_fault"}) {
            if (!s.count(key)) continue;
            const double v = num(s, key, f);
            std::snprintf(b, sizeof b, "%s = %.0f", key, v);
            report(v == 0.0, std::string("no ") + key, b);
        }
        // contact kept on every surface (a loop unstable in contact loses it: 489 bounces on 1e6 N/m
        // before the stiffness-range design, measured)
        const double bounces = num(s, "bounces_after_first_contact", f);
        std::snprintf(b, sizeof b, "%.0f", bounces);
        report(bounces == 0.0, "no bounce after first contact", b);
        if (std::fabs(k - 1e5) > 1.0) continue;  // the strict figures are for the default surface
        const double os = num(s, "force_overshoot_rel", f);
        std::snprintf(b, sizeof b, "%.1f %% <= 25 %%", 100 * os);
        report(os <= 0.25, "force overshoot at most 25 %", b);
        std::snprintf(b, sizeof b, "%.3f s <= 0.5 s", settle);
        report(settle >= 0.0 && settle <= 0.5, "settling within 0.5 s", b);
        const double ss = num(s, "force_ss_error_n", f), pred = num(s, "predicted_force_ss_error_n", f);
        const double tol = std::max(0.05 * std::fabs(pred), 0.05);
        std::snprintf(b, sizeof b, "measured %.4f N, predicted %.4f N, |diff| %.4f <= %.4f N", ss, pred,
                      std::fabs(ss - pred), tol);
        report(std::isfinite(pred) && std::fabs(ss - pred) <= tol, "ss force error as eq 8 predicts", b);
    }
    return failed ? 1 : 0;
}

}  // namespace

int main(int argc, char **argv) {
    if (hc_cli_info(argc, argv, "hiltable", usage_text)) return 0;
    try {
        if (argc >= 2 && !std::strcmp(argv[1], "--get")) {
            if (argc != 4) throw UsageError("--get takes KEY and one SUMMARY.json");
            const Summary s = load(argv[3]);
            auto it = s.find(argv[2]);
            if (it == s.end()) throw std::runtime_error(std::string(argv[3]) + ": no key '" + argv[2] + "'");
            std::printf("%s\n", it->second.c_str());
            return 0;
        }
        const bool chk = argc >= 2 && !std::strcmp(argv[1], "--check");
        std::vector<std::string> files(argv + (chk ? 2 : 1), argv + argc);
        if (files.empty()) throw UsageError("no SUMMARY.json given");
        for (const auto &f : files)
            if (!f.empty() && f[0] == '-') throw UsageError("unknown option '" + f + "'");
        return chk ? check(files) : table(files);
    } catch (const UsageError &e) {
        return hc_cli_usage_error("hiltable", usage_text, e.what());
    } catch (const std::exception &e) {
        std::fprintf(stderr, "hiltable: error: %s\n", e.what());
        return 1;
    }
}
