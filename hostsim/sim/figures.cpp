// figures.cpp: see figures.hpp.
#include "figures.hpp"

#include "../../codegen/lib/toml_checked.hpp"  // toml++ with its internal checks as exceptions

extern "C" {
#include "hc_input.h"
}

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace hc::sim {
namespace {

void read_2x2(const toml::table &t, const std::string &key, const std::string &path, double m[2][2]) {
    const toml::array *a = t[key].as_array();
    if (!a || a->size() != 2) throw std::runtime_error(path + ": '" + key + "' must be a 2x2 array");
    for (size_t i = 0; i < 2; ++i) {
        const toml::array *row = a->get(i)->as_array();
        if (!row || row->size() != 2) throw std::runtime_error(path + ": '" + key + "' must be a 2x2 array");
        for (size_t j = 0; j < 2; ++j) {
            const toml::node *n = row->get(j);
            std::optional<double> v = n->value<double>();
            if (!v || !std::isfinite(*v))
                throw std::runtime_error(path + ": '" + key + "' holds a non-finite or non-numeric entry");
            m[i][j] = *v;
        }
    }
}

}  // namespace

SampledDc load_sampled_dc(const std::string &path) {
    toml::table t;
    char *text = nullptr;
    size_t len = 0;
    const int rc = hc_input_read(path.c_str(), 1u << 16, &text, &len);  // it is about 1 KiB
    if (rc < 0) throw std::runtime_error(path + ": cannot read: " + hc_input_strerror(rc));
    const std::string body(text, len);
    std::free(text);
    try {
        t = toml::parse(body, path);
    } catch (const toml::parse_error &e) {
        std::ostringstream os;
        os << path << ":" << e.source().begin.line << ": " << e.description();
        throw std::runtime_error(os.str());
    } catch (const hc::TomlInternalError &e) {
        throw std::runtime_error(path + ": " + e.what());
    }
    SampledDc dc;
    dc.source = path;
    read_2x2(t, "sff", path, dc.sff);
    read_2x2(t, "sfx", path, dc.sfx);
    const std::optional<double> ts = t["ts_s"].value<double>();
    if (!ts || !(*ts > 0.0) || !std::isfinite(*ts)) throw std::runtime_error(path + ": 'ts_s' missing or not a positive number");
    dc.ts_s = *ts;
    return dc;
}

void check_design_step(const Scenario &sc, double design_ts_s, const std::string &design) {
    if (std::fabs(sc.control_step_s - design_ts_s) <= 1e-4 * design_ts_s) return;
    std::ostringstream os;
    os << sc.source_path << ": [sim] control_step_s = " << sc.control_step_s << " s, but design '" << design
       << "' was designed for ts_s = " << design_ts_s << " s: a controller run at another step than its "
       << "design's is another loop (use a scenario with control_step_s = " << design_ts_s << ")";
    throw std::runtime_error(os.str());
}

long first_non_finite_step(const std::vector<StepRecord> &rec) {
    for (const StepRecord &r : rec) {
        const double v[] = {r.truth.q_rad[0], r.truth.q_rad[1], r.truth.qd_rad_s[0], r.truth.qd_rad_s[1],
                            r.truth.tip_m[0], r.truth.tip_m[1], r.truth.f_n[0], r.truth.f_n[1],
                            r.sensed.f_n[0], r.sensed.f_n[1], r.tau_applied_nm[0], r.tau_applied_nm[1]};
        for (double x : v)
            if (!std::isfinite(x)) return r.k;
    }
    return -1;
}

double predict_force_ss_error_z(const SampledDc &dc, const Targets &hold, double x_o_z) {
    // eq 8, z row; x column of S_fx multiplies zero (no environment along x).
    return dc.sfx[1][1] * (hold.x_m[1] - x_o_z) + dc.sff[1][0] * hold.f_n[0] + dc.sff[1][1] * hold.f_n[1];
}

Figures compute_figures(const Scenario &sc, const std::vector<StepRecord> &rec) {
    Figures f;
    f.steps = static_cast<long>(rec.size());
    const FigureWindows &w = sc.figures;
    for (const StepRecord &r : rec) {
        f.max_penetration_m = std::max(f.max_penetration_m, r.truth.penetration_m);
        if (f.contact_time_s < 0.0 && r.first_contact_s >= 0.0) {
            f.contact_time_s = r.first_contact_s;
            continue;  // losses in the step of first touch still count below
        }
    }
    if (f.contact_time_s < 0.0) return f;
    // Bounces: contact lost after the first touch, up to contact_end_s (lift-off after).
    bool seen = false;
    for (const StepRecord &r : rec) {
        if (r.t_s >= w.contact_end_s) break;
        if (!seen) {
            if (r.first_contact_s >= 0.0) {
                seen = true;
                f.bounces_after_first_contact += r.contact_losses;
            }
            continue;
        }
        f.bounces_after_first_contact += r.contact_losses;
    }
    // Force figures over [first touch, hold end]; final = mean over the last part of the hold.
    const double ss_begin = w.hold_end_s - w.ss_fraction * (w.hold_end_s - w.hold_begin_s);
    double sum_abs = 0.0, sum_err = 0.0, sum_off = 0.0;
    long n = 0;
    for (const StepRecord &r : rec) {
        if (r.t_s >= ss_begin && r.t_s < w.hold_end_s) {
            sum_abs += std::fabs(r.truth.f_n[1]);
            sum_err += r.targets.f_n[1] - r.sensed.f_n[1];
            sum_off += r.tip_seen_m[1] - r.truth.tip_m[1];
            ++n;
        }
    }
    if (n == 0) throw std::runtime_error(sc.source_path + ": [figures] hold_s leaves no samples to average");
    f.force_final_n = sum_abs / static_cast<double>(n);
    f.force_ss_error_n = sum_err / static_cast<double>(n);
    f.seen_offset_z_m = sum_off / static_cast<double>(n);
    double last_out = -1.0;
    for (const StepRecord &r : rec) {
        if (r.t_s + sc.control_step_s < f.contact_time_s || r.t_s >= w.hold_end_s) continue;
        f.impact_peak_force_n = std::max(f.impact_peak_force_n, r.fz_peak_n);
        if (std::fabs(std::fabs(r.truth.f_n[1]) - f.force_final_n) > 0.02 * f.force_final_n) last_out = r.t_s;
    }
    f.force_overshoot_rel = f.force_final_n > 0.0 ? (f.impact_peak_force_n - f.force_final_n) / f.force_final_n : 0.0;
    if (last_out < 0.0) {
        f.force_settling_time_s = 0.0;
    } else if (last_out + sc.control_step_s < ss_begin) {
        f.force_settling_time_s = std::max(0.0, last_out + sc.control_step_s - f.contact_time_s);
    }  // else: still outside the band in the averaging window: never settled (-1)
    // x tracking during the slide.
    double se = 0.0;
    long m = 0;
    for (const StepRecord &r : rec) {
        if (r.t_s >= w.slide_begin_s && r.t_s < w.slide_end_s) {
            const double e = r.targets.x_m[0] - r.truth.tip_m[0];
            se += e * e;
            ++m;
        }
    }
    f.x_tracking_rms_m = m ? std::sqrt(se / static_cast<double>(m)) : 0.0;
    return f;
}

}  // namespace hc::sim
