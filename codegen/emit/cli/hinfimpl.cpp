// hinfimpl: the implementation stages of hinfgen as a tool of their own, so `make gen` emits every
// design in DESIGNS even where hinfgen does not (yet) call hc::impl::run_implementation itself.
//   hinfimpl --spec FILE --out DIR [--force]
// For kind = "hinf" it designs the continuous H of the same loop (no hold, no delay) for the
// paper's path and the sampled-data H_d through the w-plane, then runs run_implementation, and
// writes DIR/implementation.json (the report fields) and DIR/implementation.md (the section).
#include <CLI/CLI.hpp>

#include "codegen_version.h"

#include <chrono>
#include <filesystem>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "codegen/emit/emit.hpp"
#include "codegen/emit/implementation.hpp"
#include "codegen/emit/wplane_solver.hpp"
#include "codegen/synth/spec.hpp"

int main(int argc, char** argv) {
    CLI::App app{"hinfimpl: sampled-data design, reduction, verification and C emission of one design spec"};
    std::string spec, out;
    bool force = false;
    app.add_option("--spec", spec, "design spec (TOML)")->required();
    app.add_option("--out", out, "output directory")->required();
    app.add_flag("--force", force, "emit even if the sampled loop is unstable");
    app.set_version_flag("--version", "hinfimpl " HC_CODEGEN_VERSION, "print the tool's version (a hash of its sources) and exit");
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
    try {
        const auto t0 = std::chrono::steady_clock::now();
        hc::impl::Inputs in(hc::parse_spec(spec));  // read once, validated; every stage reads in.spec
        const hc::Spec& sp = in.spec;
        in.out_dir = out;
        std::filesystem::create_directories(out);
        in.version = HC_CODEGEN_VERSION;
        in.force = force;
        if (sp.compensator_kind == "hinf") {
            const hc::impl::WplaneSolution c = hc::impl::continuous_design(in.loop, sp.gamma_rel_tol, sp.backoff);
            in.have_continuous = true;
            in.h_continuous = c.k;
            in.gamma_opt_continuous = c.gamma_opt;
            hc::impl::set_wplane_solvers(in, sp.gamma_rel_tol, sp.backoff);
        }
        hc::impl::Outcome oc = hc::impl::run_implementation(in);
        const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::ostringstream j;
        j << "{\n  \"name\": \"" << sp.name << "\",\n  \"spec_sha256\": \"" << sp.text_sha256 << "\"";
        if (in.have_continuous) {
            char b[40];
            std::snprintf(b, sizeof b, "%.17g", in.gamma_opt_continuous);
            j << ",\n  \"gamma_opt_continuous_same_loop\": " << b;
            std::snprintf(b, sizeof b, "%.17g", oc.sampled_backoff);
            j << ",\n  \"sampled_backoff\": " << b;
        }
        for (const auto& kv : oc.json) j << ",\n  \"" << kv.first << "\": " << kv.second;
        char b[40];
        std::snprintf(b, sizeof b, "%.17g", total);
        j << ",\n  \"hinfimpl_total_s\": " << b << "\n}\n";
        hc::emit::write_file(out + "/implementation.json", j.str());
        hc::emit::write_file(out + "/implementation.md", "# " + sp.name + ": implementation report\n\n" + oc.markdown +
                                                            "\nTotal hinfimpl time " + std::string(b) + " s.\n");
        std::printf("hinfimpl: %s: emitted %s/%s order %d (full %d), gamma_emitted %.6g, gamma_opt_discrete %.6g, max|z| %.6g, %.3f s\n",
                    sp.name.c_str(), oc.candidates[oc.chosen].path.c_str(), oc.candidates[oc.chosen].method.c_str(),
                    oc.emitted_order, oc.full_order, oc.emitted.gamma, oc.gamma_opt_discrete, oc.emitted.max_abs_pole, total);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "hinfimpl: %s\n", e.what());
        return 1;
    }
    return 0;
}
