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

// The synthesis stage's checks, report and figures 3-5 (hc::check_and_report_synthesis, then
// gnuplot on figures.gp in the output folder: argv, no shell) on their own thread, started at
// construction, beside the implementation stage; finish() waits and rethrows what failed there.
// The destructor waits too, so no exit path leaves it running.
class SynthesisChecks;
hc::impl::Outcome run_beside(SynthesisChecks& checks, const hc::impl::Inputs& in);

class SynthesisChecks {
  public:
    SynthesisChecks(const hc::Spec& spec, const hc::ContinuousDesign& d, const std::string& dir, hc::Report& report, bool figures)
        : th_([this, &spec, &d, dir, &report, figures] {
              const auto t0 = std::chrono::steady_clock::now();
              try {
                  hc::check_and_report_synthesis(spec, d, dir, report, figures);
                  checks_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                  if (figures && hc::run_process({"gnuplot", "figures.gp"}, dir, "", "figures.gp.err") != 0)
                      throw std::runtime_error("gnuplot failed on " + hc::printable(dir) + "/figures.gp (see figures.gp.err)");
              } catch (...) {
                  error_ = std::current_exception();
              }
          }) {}
    ~SynthesisChecks() {
        if (th_.joinable()) th_.join();
    }
    SynthesisChecks(const SynthesisChecks&) = delete;
    SynthesisChecks& operator=(const SynthesisChecks&) = delete;
    void finish() {
        if (th_.joinable()) th_.join();
        if (error_) std::rethrow_exception(error_);
    }
    double checks_s() const { return checks_s_; }  // after finish()

  private:
    std::exception_ptr error_;
    double checks_s_ = 0.0;
    std::thread th_;  // last: started after the members it writes
};

// The implementation stage, then the synthesis checks joined: their results go into the report
// and report.md after them. A failure of the checks is reported before one of the implementation.
hc::impl::Outcome run_beside(SynthesisChecks& checks, const hc::impl::Inputs& in) {
    try {
        hc::impl::Outcome oc = hc::impl::run_implementation(in);
        checks.finish();
        return oc;
    } catch (...) {
        checks.finish();
        throw;
    }
}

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
    app.add_flag("--no-plots", no_plots, "no figures: neither their data, their gnuplot scripts nor the PNGs");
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
        const hc::ContinuousDesign design = hc::design_continuous(spec);
        std::printf("hinfgen: %s: gamma_opt %.6g, gamma_achieved %.6g, synthesis %.3f s\n", spec.name.c_str(),
                    design.hinf.gamma_opt, design.hinf.gamma_achieved, design.synthesis_s);
        SynthesisChecks checks(spec, design, out_dir, report, !no_plots);
        // stage wall times (report.json "timings", and one printed line): the gamma iteration,
        // the rest of the synthesis stage (checks, report, figure data; beside the implementation),
        // the implementation stages' own split (codegen/emit/implementation.hpp, Outcome::stage_s)
        std::vector<std::pair<std::string, double>> stages = {{"synthesis_gamma_iteration_s", design.synthesis_s}};
        if (!no_impl) {
            const auto t1 = std::chrono::steady_clock::now();
            hc::impl::Inputs in(spec);
            in.out_dir = out_dir;
            in.version = HC_CODEGEN_VERSION;
            in.force = force;
            in.plots = !no_plots;
            if (spec.compensator_kind == "hinf") {
                in.have_continuous = true;
                in.h_continuous = design.H;  // eq 10, the paper's compensator
                in.gamma_opt_continuous = design.hinf.gamma_opt;
                hc::impl::set_wplane_solvers(in, spec.gamma_rel_tol, spec.backoff);
            }
            const hc::impl::Outcome oc = run_beside(checks, in);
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
        checks.finish();
        stages.emplace_back("synthesis_checks_report_plots_s", checks.checks_s());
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
