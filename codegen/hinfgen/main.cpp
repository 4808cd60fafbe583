// hinfgen: the design tool. `hinfgen --spec FILE --out DIR` reads the spec once (hc::parse_spec:
// validated at the gate), runs the stages in order and writes everything for that design into DIR:
//   1. synthesis: model-matching plant (eqs 19-23), H-infinity gamma iteration, Q, H
//      (eq 10), independent verification; report.json, report.md, fig3_sxx.png, fig4_sff.png
//   2. implementation: hc::impl::run_implementation (codegen/emit/implementation.hpp)
//      with this synthesis's H (eq 10) as the paper's continuous path and the w-plane solver for
//      the sampled-data design: compensator.{h,c}, golden vectors, sampled_dc.toml; its fields
//      join report.json and its section joins report.md. `--no-implementation` stops after 1.
//      For [compensator] kind = "constant" specs the synthesis is the reference the baseline
//      is compared with, and the implementation stage verifies and emits the constant gain.
// Errors: every failure prints "hinfgen: <message naming file, line, condition>" and exits 1.
#include <CLI/CLI.hpp>

#include "codegen_version.h"
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include "hinfgen/synthesis_stage.hpp"
#include "codegen/lib/spawn.hpp"
#include "codegen/emit/emit.hpp"
#include "codegen/emit/implementation.hpp"
#include "codegen/emit/wplane_solver.hpp"
#include <fstream>
#include <sstream>


namespace {

// gnuplot on figures.gp in the output folder, on its own thread (argv, no shell), started at
// construction; finish() waits for it and throws if it failed. The destructor waits too, so no
// exit path leaves it running.
class AsyncPlot {
  public:
    explicit AsyncPlot(const std::string& dir) : dir_(dir) {
        if (!dir_.empty()) th_ = std::thread([this] {
            try {
                rc_ = hc::run_process({"gnuplot", "figures.gp"}, dir_, "", "figures.gp.err");
            } catch (const std::exception& e) {
                rc_ = -1;
                what_ = e.what();
            }
        });
    }
    ~AsyncPlot() {
        if (th_.joinable()) th_.join();
    }
    AsyncPlot(const AsyncPlot&) = delete;
    AsyncPlot& operator=(const AsyncPlot&) = delete;
    void finish() {
        if (th_.joinable()) th_.join();
        if (rc_ != 0)
            throw std::runtime_error("gnuplot failed on " + hc::printable(dir_) + "/figures.gp" +
                                     (what_.empty() ? std::string(" (see figures.gp.err)") : ": " + what_));
    }

  private:
    std::string dir_, what_;
    int rc_ = 0;
    std::thread th_;
};

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"hinfgen: H-infinity force-compensator design from a TOML spec (Lee and Yae eqs 10-29)"};
    std::string spec_path, out_dir, out_root;
    bool no_plots = false, no_impl = false, force = false;
    bool schema = false;
    app.add_option("--spec", spec_path, "design spec (TOML)");
    app.add_flag("--schema", schema, "print every spec key with its type, unit, range, default and meaning (Markdown), and exit");
    auto* o1 = app.add_option("--out", out_dir, "output folder (created)");
    auto* o2 = app.add_option("--out-root", out_root, "write into ROOT/<spec name>/ instead of --out");
    o1->excludes(o2);
    o2->excludes(o1);
    app.add_flag("--no-plots", no_plots, "skip the gnuplot figures");
    app.add_flag("--no-implementation", no_impl, "synthesis only: no sampled design, reduction or C emission");
    app.add_flag("--force", force, "emit even if the sampled loop (from the emitted numbers) is unstable");
    app.set_version_flag("--version", "hinfgen " HC_CODEGEN_VERSION, "print the tool's version (a hash of its sources) and exit");
    // --help / --version: stdout, exit 0; a usage error: stderr, exit 2 (CLI11's own codes are >= 100)
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        app.exit(e);
        return 2;
    }
    if (schema) {
        std::fputs(hc::schema_table().c_str(), stdout);
        return 0;
    }
    if (spec_path.empty()) {
        std::fprintf(stderr, "hinfgen: --spec FILE is required (or --schema)\nRun with --help for more information.\n");
        return 2;
    }
    try {
        const auto t0 = std::chrono::steady_clock::now();
        hc::Report report;
        report.string("tool_version", "hinfgen " HC_CODEGEN_VERSION);  // beside the spec's hash (spec_sha256)
        const hc::Spec spec = hc::parse_spec(spec_path);  // read once, validated; every stage uses it
        if (!no_impl) hc::check_implementation_scope(spec);  // before synthesis, not after it
        if (out_dir.empty() && out_root.empty()) throw std::runtime_error("one of --out DIR or --out-root ROOT is required");
        if (out_dir.empty()) out_dir = out_root + "/" + spec.name;
        std::filesystem::create_directories(out_dir);
        const auto ts = std::chrono::steady_clock::now();
        // figures 3-4: the stage writes figures.gp; gnuplot renders it on the side while the
        // implementation stages compute (joined, and its failure reported, before the end)
        const hc::ContinuousDesign design = hc::run_synthesis_stage(spec, out_dir, report, false);
        AsyncPlot figures(no_plots ? std::string() : out_dir);
        // stage wall times (report.json "timings", and one printed line): the gamma iteration,
        // then the rest of the synthesis stage (checks, report, figures 3-4), then the
        // implementation stages' own split (codegen/emit/implementation.hpp, Outcome::stage_s)
        std::vector<std::pair<std::string, double>> stages = {
            {"synthesis_gamma_iteration_s", design.synthesis_s},
            {"synthesis_checks_report_plots_s",
             std::chrono::duration<double>(std::chrono::steady_clock::now() - ts).count() - design.synthesis_s}};
        std::printf("hinfgen: %s: gamma_opt %.6g, gamma_achieved %.6g, synthesis %.3f s\n", spec.name.c_str(),
                    design.hinf.gamma_opt, design.hinf.gamma_achieved, design.synthesis_s);
        if (!no_impl) {
            const auto t1 = std::chrono::steady_clock::now();
            hc::impl::Inputs in(spec);
            in.out_dir = out_dir;
            in.version = HC_CODEGEN_VERSION;
            in.force = force;
            if (spec.compensator_kind == "hinf") {
                in.have_continuous = true;
                in.h_continuous = design.H;  // eq 10, the paper's compensator
                in.gamma_opt_continuous = design.hinf.gamma_opt;
                in.solver = hc::impl::make_wplane_solver(spec.gamma_rel_tol, spec.backoff);
                const double tol = spec.gamma_rel_tol;
                in.solver_at = [tol](const hc::StateSpace& pw, double b, double* used) {
                    return hc::impl::make_wplane_solver(tol, b, used)(pw, 2, 2);
                };
            }
            const hc::impl::Outcome oc = hc::impl::run_implementation(in);
            stages.insert(stages.end(), oc.stage_s.begin(), oc.stage_s.end());
            report.string("spec_sha256", spec.text_sha256);
            for (const auto& kv : oc.json) report.raw(kv.first, kv.second);
            if (spec.compensator_kind == "hinf") report.number("sampled_backoff", oc.sampled_backoff);
            const double impl_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
            report.number("implementation_s", impl_s);
            std::ifstream md_in(out_dir + "/report.md");
            std::ostringstream md;
            md << md_in.rdbuf() << "\n" << oc.markdown;
            hc::emit::write_file(out_dir + "/report.md", md.str());
            const auto& ch = oc.candidates[oc.chosen];
            std::printf("hinfgen: %s: emitted %s/%s order %d (full %d), gamma_emitted %.6g, gamma_opt_discrete %.6g, max|z| %.6g, implementation %.3f s\n",
                        spec.name.c_str(), ch.path.c_str(), ch.method.c_str(), oc.emitted_order, oc.full_order,
                        oc.emitted.gamma, oc.gamma_opt_discrete, oc.emitted.max_abs_pole, impl_s);
        }
        const auto tf = std::chrono::steady_clock::now();
        figures.finish();
        stages.emplace_back("synthesis_figures_wait_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - tf).count());
        const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        report.number("total_s", total_s);
        stages.emplace_back("total_s", total_s);
        std::ostringstream tj, tl;
        tj << "{";
        for (size_t i = 0; i < stages.size(); ++i) {
            char b[64];
            std::snprintf(b, sizeof b, "%.6f", stages[i].second);
            tj << (i ? ", " : "") << "\"" << stages[i].first << "\": " << b;
            tl << (i ? ", " : "") << stages[i].first << " " << b;
        }
        tj << "}";
        report.raw("timings", tj.str());
        std::printf("hinfgen: %s: stages %s\n", spec.name.c_str(), tl.str().c_str());
        report.write(out_dir + "/report.json");
        std::printf("hinfgen: %s -> %s\n", spec.name.c_str(), out_dir.c_str());
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "hinfgen: %s\n", e.what());
        return 1;
    }
}
