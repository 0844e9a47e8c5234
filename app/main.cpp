// `cdem`: one executable, one subcommand per job. Exit status: 0 success, 1 a failed run or
// verification, 2 bad input (config, command line, files).
#include "app/progress.hpp"
#include "config/keys.hpp"
#include "config/load.hpp"
#include "core/uniaxial_tension.hpp"
#include "core/verification.hpp"
#include "io/h5.hpp"
#include "io/run_file.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace {

constexpr int exit_bad_input = 2;

std::string json_number(double v) {
    if (!std::isfinite(v))
        return "null";
    return cdem::config::format_number(v);
}

int run_command(const std::string& config_path, const std::string& output,
                const std::vector<std::string>& overrides, bool json, bool quiet) {
    cdem::RunSettings settings;
    try {
        settings = cdem::config::load_file(config_path, overrides);
    } catch (const cdem::config::ConfigError& e) {
        std::cerr << "error: " << e.what() << "\n";
        return exit_bad_input;
    }
    const std::filesystem::path out(output);
    if (!out.parent_path().empty() && !std::filesystem::is_directory(out.parent_path())) {
        std::cerr << "error: -o " << output << ": folder " << out.parent_path().string()
                  << " does not exist\n";
        return exit_bad_input;
    }
    cdem::app::ProgressBar bar("tension", quiet || json);
    const cdem::TensionResult r = cdem::run_uniaxial_tension(
        settings, [&](std::int64_t done, std::int64_t total) { bar.update(done, total); });
    try {
        cdem::io::write_run_file(out, cdem::config::to_toml(settings, false), r);
    } catch (const std::exception& e) {
        std::cerr << "error: writing " << output << ": " << e.what() << "\n";
        return 1;
    }
    if (json) {
        std::cout << "{\"output\": \"" << output << "\", \"disks\": " << r.disks
                  << ", \"bonds\": " << r.bonds << ", \"time_step\": " << json_number(r.time_step)
                  << ", \"steps\": " << r.final_state.step
                  << ", \"youngs_modulus\": " << json_number(r.youngs_modulus)
                  << ", \"poisson_ratio\": " << json_number(r.poisson_ratio)
                  << ", \"reaction_mismatch\": " << json_number(r.reaction_mismatch)
                  << ", \"kinetic_to_strain\": " << json_number(r.kinetic_to_strain)
                  << ", \"unbalanced_force_ratio\": " << json_number(r.unbalanced_force_ratio)
                  << ", \"relaxed\": " << (r.relaxed ? "true" : "false") << "}\n";
    } else {
        std::printf("uniaxial tension of a %lld-disk lattice, %lld bonds, %lld steps of %.4g s\n",
                    static_cast<long long>(r.disks), static_cast<long long>(r.bonds),
                    static_cast<long long>(r.final_state.step), r.time_step);
        std::printf("  E_M  = %.6g Pa\n  nu_M = %.6g\n", r.youngs_modulus, r.poisson_ratio);
        std::printf("  quasi-static: reactions left/right differ by at most %.3g %% in the second "
                    "half of the loading; kinetic/strain energy at the end %.3g\n",
                    100.0 * r.reaction_mismatch, r.kinetic_to_strain);
        if (r.relaxed)
            std::printf("  static equilibrium: unbalanced force %.3g of the load\n",
                        r.unbalanced_force_ratio);
        else
            std::printf(
                "  warning: not relaxed within loading.relax_steps: unbalanced force %.3g "
                "of the load (loading.relax_tolerance %.3g); E_M and nu_M are approximate\n",
                r.unbalanced_force_ratio, settings.loading.relax_tolerance);
        std::printf("  written: %s (+ %s for ParaView)\n", output.c_str(),
                    cdem::io::xdmf_path(out).string().c_str());
    }
    return 0;
}

int validate_command(const std::vector<std::string>& names, bool json) {
    const auto& cases = cdem::verification_cases();
    std::vector<const cdem::VerificationCase*> chosen;
    for (const auto& n : names) {
        const auto it =
            std::find_if(cases.begin(), cases.end(), [&](auto& c) { return c.name == n; });
        if (it == cases.end()) {
            std::cerr << "error: unknown verification case '" << n << "'; accepted:";
            for (const auto& c : cases)
                std::cerr << " " << c.name;
            std::cerr << "\n";
            return exit_bad_input;
        }
        chosen.push_back(&*it);
    }
    if (chosen.empty())
        for (const auto& c : cases)
            chosen.push_back(&c);
    bool all_pass = true;
    std::ostringstream js;
    js << "[";
    for (std::size_t k = 0; k < chosen.size(); ++k) {
        const auto r = chosen[k]->run();
        all_pass = all_pass && r.pass;
        if (json) {
            js << (k ? ", " : "") << "{\"name\": \"" << r.name << "\", \"quantity\": \""
               << r.quantity << "\", \"measured\": " << json_number(r.measured)
               << ", \"reference\": " << json_number(r.reference)
               << ", \"tolerance\": " << json_number(r.tolerance)
               << ", \"pass\": " << (r.pass ? "true" : "false") << "}";
        } else {
            std::printf("%-18s %s  measured %.9g  reference %.9g  tolerance %.3g  %s\n",
                        r.name.c_str(), r.quantity.c_str(), r.measured, r.reference, r.tolerance,
                        r.pass ? "PASS" : "FAIL");
        }
    }
    if (json)
        std::cout << js.str() << "]\n";
    return all_pass ? 0 : 1;
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"cdem: cohesive-beam DEM for crack initiation and propagation in heterogeneous "
                 "brittle media (MODEL.md)"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string(CDEM_VERSION));

    auto* run = app.add_subcommand("run", "Run one specimen: quasi-static uniaxial tension of a "
                                          "lattice, written to HDF5 (H5MD) with an XDMF companion");
    std::string config_path, output;
    std::vector<std::string> overrides;
    bool json = false, quiet = false;
    run->add_option("config", config_path, "TOML config (see `cdem config --defaults`)")
        ->required()
        ->check(CLI::ExistingFile);
    run->add_option("-o,--output", output, "output HDF5 file")->required();
    run->add_option("--set", overrides,
                    "override a config key, e.g. --set solver.local_damping=0.5")
        ->take_all();
    run->add_flag("--json", json, "print the summary as JSON");
    run->add_flag("-q,--quiet", quiet, "no progress bar");

    auto* validate = app.add_subcommand(
        "validate", "Run the analytic verification cases and compare with their references");
    std::vector<std::string> names;
    validate->add_option("names", names, "cases to run (default: all)");
    bool validate_json = false;
    validate->add_flag("--json", validate_json, "print a JSON list of results");
    bool list = false;
    validate->add_flag("--list", list, "list the cases and exit");

    auto* config = app.add_subcommand("config", "Show configuration keys");
    bool show_defaults = false;
    config->add_flag("--defaults", show_defaults,
                     "print every key with its default, unit, accepted range and meaning");
    std::string check_path;
    config->add_option("--check", check_path, "read and validate a config, print it resolved");

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e);
        return code == 0 ? 0 : exit_bad_input;
    }

    try {
        if (*run)
            return run_command(config_path, output, overrides, json, quiet);
        if (*validate) {
            if (list) {
                for (const auto& c : cdem::verification_cases())
                    std::printf("%-18s %s\n", c.name.c_str(), c.description.c_str());
                return 0;
            }
            return validate_command(names, validate_json);
        }
        if (*config) {
            if (!check_path.empty()) {
                try {
                    std::cout << cdem::config::to_toml(cdem::config::load_file(check_path), false);
                } catch (const cdem::config::ConfigError& e) {
                    std::cerr << "error: " << e.what() << "\n";
                    return exit_bad_input;
                }
                return 0;
            }
            std::cout << "# cdem configuration: every key with its default\n"
                      << cdem::config::to_toml(cdem::config::defaults(), true);
            return 0;
        }
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
