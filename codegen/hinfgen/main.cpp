// hinfgen: the design tool. `hinfgen --spec FILE --out DIR` runs the stages in order and writes
// everything for that design into DIR:
//   1. synthesis (issue 3): model-matching plant (eqs 19-23), H-infinity gamma iteration, Q, H
//      (eq 10), independent verification; report.json, report.md, fig3_sxx.png, fig4_sff.png
//   2. implementation (issue 4, branch emit): hc::impl::run_implementation (codegen/emit/
//      implementation.hpp) is linked in (HINFGEN_EXTRA_OBJS) but not yet called here: `make gen`
//      runs it through the emit engineer's tool build/bin/hinfimpl into the same folder
//      (implementation.json/md, compensator.{h,c}). Calling it here is the next step; it needs one
//      agreed H (theirs is designed on the same loop by their own continuous_design()).
// Errors: every failure prints "hinfgen: <message naming file, line, condition>" and exits 1.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "hinfgen/synthesis_stage.hpp"


int main(int argc, char** argv) {
    CLI::App app{"hinfgen: H-infinity force-compensator design from a TOML spec (Lee and Yae eqs 10-29)"};
    std::string spec_path, out_dir, out_root;
    bool no_plots = false;
    app.add_option("--spec", spec_path, "design spec (TOML)")->required();
    auto* o1 = app.add_option("--out", out_dir, "output folder (created)");
    auto* o2 = app.add_option("--out-root", out_root, "write into ROOT/<spec name>/ instead of --out");
    o1->excludes(o2);
    o2->excludes(o1);
    app.add_flag("--no-plots", no_plots, "skip the gnuplot figures");
    CLI11_PARSE(app, argc, argv);
    try {
        const auto t0 = std::chrono::steady_clock::now();
        hc::Report report;
        const hc::Spec spec = hc::parse_spec(spec_path);
        if (out_dir.empty() && out_root.empty()) throw std::runtime_error("one of --out DIR or --out-root ROOT is required");
        if (out_dir.empty()) out_dir = out_root + "/" + spec.name;
        std::filesystem::create_directories(out_dir);
        const hc::ContinuousDesign design = hc::run_synthesis_stage(spec, out_dir, report, !no_plots);
        report.number("total_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        report.write(out_dir + "/report.json");
        std::printf("hinfgen: %s: gamma_opt %.6g, gamma_achieved %.6g, synthesis %.3f s -> %s\n", spec.name.c_str(),
                    design.hinf.gamma_opt, design.hinf.gamma_achieved, design.synthesis_s, out_dir.c_str());
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "hinfgen: %s\n", e.what());
        return 1;
    }
}
