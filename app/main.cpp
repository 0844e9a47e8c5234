// `cdem`: one executable, one subcommand per job. Exit status: 0 success, 1 a failed run or
// verification, 2 bad input (config, command line, files).
#include "app/progress.hpp"
#include "config/keys.hpp"
#include "config/load.hpp"
#include "config/material_file.hpp"
#include "core/calibration.hpp"
#include "core/feasibility.hpp"
#include "core/fracture.hpp"
#include "core/parallel.hpp"
#include "core/report_fields.hpp"
#include "core/tools.hpp"
#include "core/uniaxial_tension.hpp"
#include "core/verification.hpp"
#include "io/calibration_file.hpp"
#include "io/fracture_file.hpp"
#include "io/h5.hpp"
#include "io/packing_file.hpp"
#include "io/picture.hpp"
#include "io/run_file.hpp"
#include "io/study_reader.hpp"
#include "studies/analysis.hpp"
#include "studies/mpi_runner.hpp"
#include "studies/runner.hpp"
#include "studies/study.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <thread>
#include <tuple>
#include <variant>

namespace {

constexpr int exit_bad_input = 2;

std::string json_number(double v) {
    if (!std::isfinite(v))
        return "null";
    return cdem::config::format_number(v);
}

// Bad input of any kind: the message, and exit status 2.
struct BadInput : std::runtime_error {
    using std::runtime_error::runtime_error;
};

cdem::RunSettings load_settings(const std::string& path,
                                const std::vector<std::string>& overrides) {
    try {
        return cdem::config::load_file(path, overrides);
    } catch (const cdem::config::ConfigError& e) {
        throw BadInput(e.what());
    }
}

// A run larger than the machine is refused before it starts (core/feasibility.hpp), rather than
// dying of an allocation failure hours in. `at_once` runs share the memory.
void check_memory(const cdem::RunSettings& s, const std::string& what, int at_once = 1) {
    const double need = cdem::memory_estimate_bytes(s) * at_once;
    const double have = cdem::machine_memory_bytes();
    if (need <= have)
        return;
    const double gib = 1024.0 * 1024.0 * 1024.0;
    char text[512];
    std::snprintf(
        text, sizeof text,
        "%s: %lld disks need about %.1f GiB (%.0f MiB + %.0f kiB per disk%s), more "
        "than the %.1f GiB this machine has; lower packing.disks (or the lattice's "
        "specimen.columns and specimen.rows)%s",
        what.c_str(), static_cast<long long>(cdem::expected_disks(s)), need / gib,
        cdem::memory_base_bytes / (1 << 20), cdem::memory_bytes_per_disk / 1024.0,
        at_once > 1 ? (", times " + std::to_string(at_once) + " realisations at once").c_str() : "",
        have / gib, at_once > 1 ? " or --threads" : "");
    throw BadInput(text);
}

void check_output_folder(const std::string& output) {
    const std::filesystem::path out(output);
    if (!out.parent_path().empty() && !std::filesystem::is_directory(out.parent_path()))
        throw BadInput("-o " + output + ": folder " + out.parent_path().string() +
                       " does not exist");
}

// The specimen of the settings: built (lattice, packing) or loaded (a packing file). Layouts and
// files that cannot be had are bad input.
cdem::Specimen make_specimen(const cdem::RunSettings& s) {
    try {
        if (s.specimen.kind == "file") {
            if (s.specimen.file.empty())
                throw BadInput("specimen.kind = \"file\" needs specimen.file, the packing to load");
            auto loaded = cdem::io::read_packing_file(s.specimen.file, s.matrix.density,
                                                      s.specimen.thickness);
            return cdem::specimen_from_disks(std::move(loaded.particles),
                                             {0.0, 0.0, loaded.width, loaded.height}, loaded.pairs,
                                             s);
        }
        return cdem::build_specimen(s);
    } catch (const cdem::io::FileError& e) {
        throw BadInput(std::string("specimen.file: ") + e.what());
    } catch (const cdem::LayoutError& e) {
        throw BadInput(std::string("[fibres]: ") + e.what());
    } catch (const std::invalid_argument& e) {
        throw BadInput(e.what());
    }
}

// The crack pattern over ⟨σ_h⟩₊ of a failure run (`--png`).
void write_picture(const std::string& png, const cdem::FractureResult& r,
                   const std::vector<cdem::Circle>& fibres,
                   const std::vector<cdem::Circle>& holes) {
    const auto& p = r.final_state.particles;
    std::vector<double> field(p.size());
    for (std::size_t k = 0; k < p.size(); ++k)
        field[k] = cdem::positive_part(cdem::hydrostatic(r.stresses.xx[k], r.stresses.yy[k]));
    const auto b = cdem::specimen_bounds(p);
    // The drawn box takes in the disk tools (rollers, indenter), at their final position.
    cdem::Box box{b.xmin, b.ymin, b.xmax, b.ymax};
    std::vector<cdem::Circle> tools;
    for (const cdem::RigidTool& t : r.final_state.contact.tools)
        if (t.shape == cdem::ToolShape::disk) {
            tools.push_back({t.x, t.y, t.radius});
            box = {std::min(box.xmin, t.x - t.radius), std::min(box.ymin, t.y - t.radius),
                   std::max(box.xmax, t.x + t.radius), std::max(box.ymax, t.y + t.radius)};
        }
    auto picture = cdem::io::crack_picture_of(p, r.final_state.bonds, field, box);
    picture.failed = r.failed;
    picture.fibres = fibres;
    picture.holes = holes;
    picture.tools = tools;
    if (!r.cracks.cracks.empty()) {
        picture.path_x = r.cracks.cracks.front().path_x;
        picture.path_y = r.cracks.cracks.front().path_y;
    }
    cdem::io::write_crack_picture(png, picture);
}

int failure_command(const cdem::RunSettings& settings, cdem::Specimen specimen,
                    const std::string& output, const std::string& png, bool json, bool quiet) {
    const std::vector<cdem::Circle> fibres = specimen.fibres.fibres, holes = specimen.holes;
    cdem::app::ProgressBar bar("failure", quiet || json);
    const auto start = std::chrono::steady_clock::now();
    cdem::FractureResult r;
    try {
        r = cdem::run_to_failure(
            settings, std::move(specimen),
            [&](std::int64_t done, std::int64_t total) { bar.update(done, total); });
    } catch (const std::invalid_argument& e) {
        throw BadInput(e.what());
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    try {
        cdem::io::write_fracture_file(output, cdem::config::to_toml(settings, false), r);
        if (!png.empty())
            write_picture(png, r, fibres, holes);
    } catch (const std::exception& e) {
        std::cerr << "error: writing " << output << ": " << e.what() << "\n";
        return 1;
    }
    const auto& q = r.report;
    const double bond_steps =
        static_cast<double>(r.final_state.bonds.size()) * static_cast<double>(q.steps);
    if (json) {
        nlohmann::ordered_json o;
        o["output"] = output;
        o["disks"] = r.final_state.particles.size();
        o["bonds"] = r.final_state.bonds.size();
        o["seconds"] = seconds;
        o["ns_per_bond_step"] = 1e9 * seconds / bond_steps;
        for (const cdem::ReportField& f : cdem::report_fields())
            std::visit([&](auto member) { o[f.name] = q.*member; }, f.member);
        o["events"] = r.events.size();
        std::cout << o.dump() << "\n";
        return 0;
    }
    std::printf("loading to failure: %s after %lld steps (%.1f s, %.1f ns per bond-step)\n",
                q.status.c_str(), static_cast<long long>(q.steps), seconds,
                1e9 * seconds / bond_steps);
    if (!q.message.empty())
        std::printf("  %s\n", q.message.c_str());
    std::printf("  peak load %.6g N at %.4g m; first mechanism %s\n", q.peak_load,
                q.displacement_at_peak, q.first_mechanism.c_str());
    std::printf("  first matrix failure at %.6g N, first interface damage at %.6g N, first "
                "interface break at %.6g N\n",
                q.first_matrix_failure_load, q.first_interface_onset_load,
                q.first_interface_break_load);
    std::printf("  failed disks %lld; broken bonds: matrix %lld, interface %lld, fibre %lld\n",
                static_cast<long long>(q.failed_disks),
                static_cast<long long>(q.broken_matrix_bonds),
                static_cast<long long>(q.broken_interface_bonds),
                static_cast<long long>(q.broken_fibre_bonds));
    std::printf("  dissipated: fracture %.4g J, debonding %.4g J (main: %s); energy balance error "
                "%.3g %%\n",
                q.fracture_energy, q.interface_energy, q.main_dissipation.c_str(),
                100.0 * q.energy_balance_error);
    std::printf("  debonded interface: %.3g at the peak, %.3g at the end; %lld fibres over %g deg "
                "or more (longest %.0f deg); interface share of the fracture work %.3g\n",
                q.debonded_fraction_at_peak, q.debonded_fraction_at_end,
                static_cast<long long>(q.debonded_fibres), settings.failure.debond_arc,
                q.largest_debonded_arc, q.energy_partition);
    std::printf("  cracks %lld; main crack: %lld failed disks, %lld broken bonds, length %.4g m, "
                "tortuosity %.3g, %.1f deg to the load axis\n",
                static_cast<long long>(q.cracks), static_cast<long long>(q.main_crack_disks),
                static_cast<long long>(q.main_crack_bonds), q.main_crack_length,
                q.main_crack_tortuosity, q.main_crack_angle);
    std::printf("  main crack along fibre interfaces over %.3g of its path, linking %lld fibres\n",
                q.main_crack_interface_fraction, static_cast<long long>(q.main_crack_fibres));
    std::printf("  initiation at (%.4g, %.4g) m under %.6g N (%.4g MPa nominal)", q.initiation_x,
                q.initiation_y, q.initiation_load, 1e-6 * q.initiation_stress);
    if (q.initiation_on != "none")
        std::printf(", on the %s at %.1f deg from the load axis, %.3g m from its edge",
                    q.initiation_on.c_str(), q.initiation_angle, q.initiation_distance);
    std::printf("\n");
    std::printf("  written: %s (+ .xdmf)%s%s\n", output.c_str(), png.empty() ? "" : ", ",
                png.c_str());
    return 0;
}

int run_command(const std::string& config_path, const std::string& output,
                const std::vector<std::string>& overrides, bool json, bool quiet,
                const std::string& png, bool check_state) {
    cdem::RunSettings settings = load_settings(config_path, overrides);
    settings.solver.check_state = settings.solver.check_state || check_state;
    check_memory(settings, config_path);
    check_output_folder(output);
    if (!png.empty())
        check_output_folder(png);
    const std::filesystem::path out(output);
    cdem::Specimen specimen = make_specimen(settings);
    if (settings.loading.protocol == "failure")
        return failure_command(settings, std::move(specimen), output, png, json, quiet);
    cdem::app::ProgressBar bar("tension", quiet || json);
    const cdem::TensionResult r = cdem::run_uniaxial_tension(
        settings, std::move(specimen),
        [&](std::int64_t done, std::int64_t total) { bar.update(done, total); });
    try {
        cdem::io::write_run_file(out, cdem::config::to_toml(settings, false), r);
    } catch (const std::exception& e) {
        std::cerr << "error: writing " << output << ": " << e.what() << "\n";
        return 1;
    }
    if (json) {
        std::cout << "{\"output\": \"" << output << "\", \"disks\": " << r.disks
                  << ", \"bonds\": " << r.bonds << ", \"time_step\": " << json_number(r.time_step)
                  << ", \"solver\": \"" << settings.loading.solver << "\""
                  << ", \"steps\": " << r.final_state.step
                  << ", \"static_iterations\": " << r.static_iterations
                  << ", \"loading_steps\": " << r.schedule.loading_steps
                  << ", \"transit_time\": " << json_number(r.schedule.transit_time)
                  << ", \"wave_speed\": " << json_number(r.schedule.wave_speed)
                  << ", \"youngs_estimate\": " << json_number(r.schedule.youngs_estimate)
                  << ", \"youngs_modulus\": " << json_number(r.youngs_modulus)
                  << ", \"poisson_ratio\": " << json_number(r.poisson_ratio)
                  << ", \"reaction_mismatch\": " << json_number(r.reaction_mismatch)
                  << ", \"kinetic_to_strain\": " << json_number(r.kinetic_to_strain)
                  << ", \"unbalanced_force_ratio\": " << json_number(r.unbalanced_force_ratio)
                  << ", \"relaxed\": " << (r.relaxed ? "true" : "false") << "}\n";
    } else {
        const bool direct = settings.loading.solver == "static";
        const char* kind = settings.specimen.kind == "triangular_lattice" ? "lattice" : "packing";
        if (direct)
            std::printf("uniaxial tension of a %lld-disk %s, %lld bonds, solved statically (%lld "
                        "Newton corrections)\n",
                        static_cast<long long>(r.disks), kind, static_cast<long long>(r.bonds),
                        static_cast<long long>(r.static_iterations));
        else
            std::printf("uniaxial tension of a %lld-disk %s, %lld bonds, %lld steps of %.4g s "
                        "(loading %lld steps = %g elastic transit times of %.4g s)\n",
                        static_cast<long long>(r.disks), kind, static_cast<long long>(r.bonds),
                        static_cast<long long>(r.final_state.step), r.time_step,
                        static_cast<long long>(r.schedule.loading_steps),
                        static_cast<double>(r.schedule.loading_steps) * r.time_step /
                            r.schedule.transit_time,
                        r.schedule.transit_time);
        std::printf("  E_M  = %.6g Pa\n  nu_M = %.6g\n", r.youngs_modulus, r.poisson_ratio);
        if (direct)
            std::printf("  equilibrium: reactions left/right balance to %.3g %%\n",
                        100.0 * r.reaction_mismatch);
        else
            std::printf("  quasi-static: reactions left/right differ by at most %.3g %% in the "
                        "second half of the loading; kinetic/strain energy at the end %.3g\n",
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

int pack_command(const std::string& config_path, const std::string& output,
                 std::vector<std::string> overrides, const std::optional<std::int64_t>& seed,
                 bool json) {
    if (seed)
        overrides.push_back("packing.seed=" + std::to_string(*seed));
    overrides.push_back("specimen.kind=packing");
    const cdem::RunSettings settings = load_settings(config_path, overrides);
    check_memory(settings, config_path);
    check_output_folder(output);
    if (!json)
        std::fprintf(stderr, "pack: %lld disks, growth rate %g, seed %lld ...\n",
                     static_cast<long long>(settings.packing.disks), settings.packing.growth_rate,
                     static_cast<long long>(settings.packing.seed));
    const auto start = std::chrono::steady_clock::now();
    const cdem::Specimen specimen = make_specimen(settings);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const cdem::SpecimenQuality q = cdem::specimen_quality(specimen);
    try {
        cdem::io::write_packing_file(output, cdem::config::to_toml(settings, false), specimen, q,
                                     settings.packing.seed, settings.fibres.seed);
    } catch (const std::exception& e) {
        std::cerr << "error: writing " << output << ": " << e.what() << "\n";
        return 1;
    }
    const auto& st = specimen.packing;
    if (json) {
        std::ostringstream h;
        for (std::size_t k = 0; k < q.coordination_histogram.size(); ++k)
            h << (k ? ", " : "") << q.coordination_histogram[k];
        std::cout << "{\"output\": \"" << output << "\", \"n_particles\": " << q.disks
                  << ", \"n_bonds\": " << q.bonds << ", \"compacity\": " << json_number(q.compacity)
                  << ", \"coordination_mean\": " << json_number(q.coordination_mean)
                  << ", \"coordination_histogram\": [" << h.str() << "]"
                  << ", \"radius_mean\": " << json_number(q.radius_mean)
                  << ", \"radius_cov\": " << json_number(q.radius_cov)
                  << ", \"fabric_anisotropy\": " << json_number(q.fabric_anisotropy)
                  << ", \"n_rattlers\": " << q.rattlers
                  << ", \"max_overlap\": " << json_number(q.max_overlap)
                  << ", \"gap_tolerance\": " << json_number(q.gap_tolerance)
                  << ", \"fibre_fraction\": " << json_number(q.fibre_fraction_disks)
                  << ", \"fibre_fraction_circles\": " << json_number(q.fibre_fraction_circles)
                  << ", \"n_fibres\": " << q.n_fibres
                  << ", \"min_fibre_gap\": " << json_number(q.min_fibre_gap)
                  << ", \"collisions\": " << st.collisions
                  << ", \"jammed\": " << (st.jammed ? "true" : "false")
                  << ", \"seconds\": " << json_number(seconds)
                  << ", \"seed\": " << settings.packing.seed << "}\n";
        return 0;
    }
    std::printf(
        "packing of %lld disks in %.2f s (%lld collisions, %.0f per disk; %s at %.4f of the "
        "target scale)\n",
        static_cast<long long>(q.disks), seconds, static_cast<long long>(st.collisions),
        static_cast<double>(st.collisions) /
            static_cast<double>(std::max<std::int64_t>(q.disks, 1)),
        st.jammed ? "jammed" : "reached the target", st.final_scale);
    std::printf("  compacity          %.4f (target %.4f)\n", q.compacity,
                settings.packing.target_compacity);
    std::printf("  coordination       %.3f (gap tolerance %.4g mean radii)\n", q.coordination_mean,
                q.gap_tolerance);
    std::printf("  coordination hist ");
    for (std::size_t k = 0; k < q.coordination_histogram.size(); ++k)
        std::printf(" %zu:%lld", k, static_cast<long long>(q.coordination_histogram[k]));
    std::printf("\n  radius             mean %.6g m, CoV %.4f\n", q.radius_mean, q.radius_cov);
    std::printf("  fabric anisotropy  %.4f\n", q.fabric_anisotropy);
    std::printf("  rattlers           %lld (%s)\n", static_cast<long long>(q.rattlers),
                settings.bonding.rattlers == "bond" ? "bonded to nearest neighbours" : "removed");
    std::printf("  largest overlap    %.3g mean radii\n", q.max_overlap);
    if (q.n_fibres > 0)
        std::printf(
            "  fibres             %lld, V_f %.4f from disks, %.4f from circles, min gap %.4g m\n",
            static_cast<long long>(q.n_fibres), q.fibre_fraction_disks, q.fibre_fraction_circles,
            q.min_fibre_gap);
    std::printf("  written: %s (+ %s for ParaView)\n", output.c_str(),
                cdem::io::xdmf_path(output).string().c_str());
    return 0;
}

int calibrate_command(const std::string& config_path, const std::string& output, std::string curves,
                      std::string name, const std::vector<std::string>& overrides, bool json,
                      bool quiet, const std::string& command_line) {
    const cdem::RunSettings settings = load_settings(config_path, overrides);
    check_output_folder(output);
    const std::filesystem::path out(output);
    if (curves.empty())
        curves = std::filesystem::path(out).replace_extension(".h5").string();
    check_output_folder(curves);
    if (name.empty())
        name = out.stem().string();
    if (settings.calibration.radius_ratio_min >= settings.calibration.radius_ratio_max)
        throw BadInput(config_path + ": calibration.radius_ratio_min = " +
                       json_number(settings.calibration.radius_ratio_min) +
                       " must be below calibration.radius_ratio_max = " +
                       json_number(settings.calibration.radius_ratio_max));
    if (!json)
        std::fprintf(stderr,
                     "calibrate %s: %lld packings of %lld disks, r_mu in [%g, %g] (%lld points), "
                     "targets E = %g Pa, nu = %g, sigma_t = %g Pa\n",
                     name.c_str(), static_cast<long long>(settings.calibration.packings),
                     static_cast<long long>(settings.packing.disks),
                     settings.calibration.radius_ratio_min, settings.calibration.radius_ratio_max,
                     static_cast<long long>(settings.calibration.sweep_points),
                     settings.calibration.youngs_modulus, settings.calibration.poisson_ratio,
                     settings.calibration.tensile_strength);
    const auto start = std::chrono::steady_clock::now();
    cdem::app::ProgressBar bar("calibrate", quiet || json);
    cdem::CalibrationResult result;
    try {
        result = cdem::calibrate(
            settings, [&](std::int64_t done, std::int64_t total) { bar.update(done, total); });
    } catch (const cdem::LayoutError& e) {
        throw BadInput(std::string("[fibres]: ") + e.what());
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // The curves first: they are kept even when the inversion failed.
    try {
        cdem::io::write_calibration_file(curves, cdem::config::to_toml(settings, false), result);
    } catch (const std::exception& e) {
        std::cerr << "error: writing " << curves << ": " << e.what() << "\n";
        return 1;
    }
    const cdem::config::MaterialRecord record{name,    command_line, curves,
                                              seconds, &settings,    &result};
    if (!result.ok) {
        std::cerr << "error: calibration of " << name << " failed: " << result.failure
                  << "\n  the curves are in " << curves << "; " << output << " was not written\n";
        if (json)
            std::cout << cdem::config::material_json(record) << "\n";
        return 1;
    }
    {
        const std::string partial = output + ".partial";
        std::ofstream file(partial);
        file << cdem::config::material_toml(record);
        file.close();
        if (!file) {
            std::cerr << "error: cannot write " << output << "\n";
            return 1;
        }
        std::filesystem::rename(partial, output);
    }
    if (json) {
        std::cout << cdem::config::material_json(record) << "\n";
        return 0;
    }
    const auto& r = result;
    std::printf("calibrated %s in %.1f s over %zu packings\n", name.c_str(), seconds,
                r.packings.size());
    std::printf("  beam_radius_ratio r_mu = %.6g\n  beam_modulus E_mu      = %.6g Pa\n",
                r.radius_ratio, r.beam_modulus);
    if (settings.calibration.tensile_strength > 0.0)
        std::printf("  strength sigma_f^mu    = %.6g Pa\n", r.strength);
    std::printf("  achieved (mean +- std): E_M = %.6g +- %.3g Pa (target %.6g), nu_M = %.4f +- "
                "%.4f (target %.4f)\n",
                r.youngs_modulus.mean, r.youngs_modulus.std, settings.calibration.youngs_modulus,
                r.poisson_ratio.mean, r.poisson_ratio.std, settings.calibration.poisson_ratio);
    std::printf("  affine fit:             E_M = %.6g +- %.3g Pa, nu_M = %.4f +- %.4f\n",
                r.youngs_modulus_affine.mean, r.youngs_modulus_affine.std,
                r.poisson_ratio_affine.mean, r.poisson_ratio_affine.std);
    if (settings.calibration.tensile_strength > 0.0)
        std::printf("  strength at first failure: %.6g +- %.3g Pa (target %.6g)\n",
                    r.tensile_strength.mean, r.tensile_strength.std,
                    settings.calibration.tensile_strength);
    std::printf("  written: %s, curves in %s\n", output.c_str(), curves.c_str());
    return 0;
}

// The shipped calibrations --full verifies: each calibration config with its material file.
constexpr const char* shipped_materials[] = {"alumina", "aluminium"};

int validate_command(const std::vector<std::string>& names, bool json, bool full,
                     std::int64_t realisations, double explicit_slowdown) {
    cdem::VerificationOptions options;
    options.full = full;
    options.realisations = realisations;
    options.explicit_slowdown = explicit_slowdown;
    const bool wants_calibration =
        names.empty() || std::find(names.begin(), names.end(), "calibration") != names.end();
    if (full && wants_calibration)
        for (const char* material : shipped_materials)
            options.calibrated.push_back(load_settings(
                std::string("configs/calibration/") + material + ".toml",
                {std::string("matrix.file=configs/materials/") + material + ".toml"}));
    // The failure checks run on the shipped cases (from the repository root).
    for (const char* name : {"single_fibre", "plate_with_hole", "three_point_bending"}) {
        const std::string file = std::string("configs/cases/") + name + ".toml";
        if (std::filesystem::exists(file))
            options.cases.emplace(name, load_settings(file, {}));
    }
    const auto cases = cdem::verification_cases(cdem::config::defaults(), options);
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
    std::vector<std::string> failed;
    std::size_t checks = 0;
    std::ostringstream js;
    js << "[";
    bool first = true;
    for (const auto* c : chosen) {
        for (const auto& r : c->run()) {
            all_pass = all_pass && r.pass;
            ++checks;
            if (!r.pass)
                failed.push_back(r.name);
            if (json) {
                js << (first ? "" : ", ") << "{\"name\": \"" << r.name << "\", \"quantity\": \""
                   << r.quantity << "\", \"measured\": " << json_number(r.measured)
                   << ", \"reference\": " << json_number(r.reference)
                   << ", \"tolerance\": " << json_number(r.tolerance)
                   << ", \"pass\": " << (r.pass ? "true" : "false") << "}";
                first = false;
            } else {
                std::printf("%-26s %-30s measured %-14.9g reference %-10.6g tolerance %-8.3g %s\n",
                            r.name.c_str(), r.quantity.c_str(), r.measured, r.reference,
                            r.tolerance, r.pass ? "PASS" : "FAIL");
                std::fflush(stdout);
            }
        }
    }
    if (json) {
        std::cout << js.str() << "]\n";
    } else {
        std::printf("validate: %zu of %zu checks pass", checks - failed.size(), checks);
        for (std::size_t k = 0; k < failed.size(); ++k)
            std::printf("%s%s", k == 0 ? "; failed: " : ", ", failed[k].c_str());
        std::printf("\n");
    }
    return all_pass ? 0 : 1;
}

// `--shard k/n`: 0 <= k < n.
std::pair<int, int> parse_shard(const std::string& text) {
    const auto slash = text.find('/');
    try {
        if (slash != std::string::npos) {
            std::size_t a = 0, b = 0;
            const int k = std::stoi(text.substr(0, slash), &a);
            const int n = std::stoi(text.substr(slash + 1), &b);
            if (a == slash && b == text.size() - slash - 1 && n >= 1 && k >= 0 && k < n)
                return {k, n};
        }
    } catch (const std::exception&) {
    }
    throw BadInput("--shard " + text +
                   ": expected k/n with 0 <= k < n, e.g. --shard 0/4 (a job "
                   "array's task id over its size)");
}

// After the counts: failures and rate, and for a precision study the round (the highest a cell
// is in) of the most a cell can have, and the cap per cell.
std::string study_note(const cdem::study::Progress& p, double elapsed,
                       const cdem::study::StudyDefinition& d) {
    char note[160];
    const double rate = elapsed > 0.0 ? 60.0 * static_cast<double>(p.done) / elapsed : 0.0;
    std::snprintf(note, sizeof note, "| %lld failed | %.2f/min |", static_cast<long long>(p.failed),
                  rate);
    std::string out = note;
    if (d.precision) {
        std::snprintf(note, sizeof note, " round %lld of at most %lld, cap %lld per cell |",
                      static_cast<long long>(p.round), static_cast<long long>(p.rounds),
                      static_cast<long long>(d.precision->max_realisations));
        out += note;
    }
    return out;
}

// What a merge left out, on stderr: a line per damaged record (its file and what is wrong) and a
// summary, and the note on an unreadable study.h5 it replaced. Returns the exit status: 2
// (exit_bad_input: bad input files) when a record was damaged, else 0.
int report_merge(const char* who, const std::string& dir,
                 const std::vector<cdem::io::DamagedRecord>& damaged, const std::string& replaced) {
    if (!replaced.empty())
        std::fprintf(stderr, "%s: %s: replaced, rebuilt from the records\n", who, replaced.c_str());
    for (const cdem::io::DamagedRecord& d : damaged)
        std::fprintf(stderr, "%s: %s: %s\n", who, d.path.c_str(), d.reason.c_str());
    if (damaged.empty())
        return 0;
    std::fprintf(stderr,
                 "%s: %zu record%s damaged, not merged and left as %s: run the study again "
                 "(`cdem study STUDY.toml -o %s`) to set %s aside as .corrupt and run %s again\n",
                 who, damaged.size(), damaged.size() == 1 ? "" : "s",
                 damaged.size() == 1 ? "it is" : "they are", dir.c_str(),
                 damaged.size() == 1 ? "it" : "them", damaged.size() == 1 ? "it" : "them");
    return exit_bad_input;
}

int study_command(const std::string& file, const std::string& dir, int threads, bool force,
                  const std::string& shard, bool json, bool quiet, bool check_state) {
    namespace st = cdem::study;
    st::ResolvedStudy study;
    st::RunOptions options;
    options.threads = threads;
    options.force = force;
    if (!shard.empty())
        std::tie(options.shard, options.shards) = parse_shard(shard);
    try {
        study = st::load_study(file);
    } catch (const st::StudyError& e) {
        throw BadInput(e.what());
    }
    study.check_state = check_state;
    try {
        st::check_options(study, options);
    } catch (const st::StudyError& e) {
        throw BadInput(e.what());
    }
    {
        const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
        const int at_once = static_cast<int>(std::min<std::int64_t>(
            threads > 0 ? threads : cores,
            static_cast<std::int64_t>(study.cells.size()) * study.definition.realisations));
        for (const st::Cell& cell : study.cells)
            check_memory(st::realisation_settings(cell, {}),
                         file + ": case '" + cell.case_name + "', variant '" + cell.variant + "'",
                         at_once);
    }
    const bool mpi = st::launched_by_mpi() && st::mpi_available();
    cdem::app::ProgressBar bar("study " + study.definition.name, quiet || json);
    bar.every_item();
    const auto start = std::chrono::steady_clock::now();
    const auto progress = [&](const st::Progress& p) {
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        bar.update(p.done, p.total, study_note(p, elapsed, study.definition));
    };
    st::StudyOutcome out;
    int rank = 0;
    try {
        if (mpi) {
            out = st::run_study_mpi(study, dir, options, progress, &rank);
        } else {
            st::prepare_folder(study, dir, options.force);
            out = st::run_study(study, dir, options, progress);
        }
    } catch (const st::StudyError& e) {
        throw BadInput(e.what());
    }
    if (rank != 0)
        return 0;
    const int merge_status = report_merge("study", dir, out.damaged, out.replaced);
    const double per_minute =
        out.seconds > 0.0 ? 60.0 * static_cast<double>(out.ran) / out.seconds : 0.0;
    if (json) {
        std::cout << "{\"study\": \"" << study.definition.name << "\", \"hash\": \"" << study.hash
                  << "\", \"folder\": \"" << dir << "\", \"realisations\": " << out.realisations
                  << ", \"already\": " << out.already << ", \"ran\": " << out.ran
                  << ", \"failed\": " << out.failed << ", \"merged\": " << out.merged
                  << ", \"damaged\": " << out.damaged.size()
                  << ", \"seconds\": " << json_number(out.seconds)
                  << ", \"busy_seconds\": " << json_number(out.busy_seconds)
                  << ", \"per_minute\": " << json_number(per_minute) << "}\n";
        return merge_status;
    }
    std::printf("study '%s' (hash %s): %lld realisations in %zu cells; %lld already recorded, "
                "%lld run now in %.1f s (%.2f per minute), %lld of them did not end normally\n",
                study.definition.name.c_str(), study.hash.c_str(),
                static_cast<long long>(out.realisations), study.cells.size(),
                static_cast<long long>(out.already), static_cast<long long>(out.ran), out.seconds,
                per_minute, static_cast<long long>(out.failed));
    if (out.merged >= 0)
        std::printf("  merged %lld records: %s\n", static_cast<long long>(out.merged),
                    (std::filesystem::path(dir) / "study.h5").c_str());
    else
        std::printf("  shard %d/%d done; when every shard is: cdem collect %s\n", options.shard,
                    options.shards, dir.c_str());
    return merge_status;
}

// `cdem collect DIR`: every valid record merged; a damaged one named with what is wrong (exit
// status 2), left as it is for `cdem study` to set aside and run again.
int collect_command(const std::string& dir) {
    try {
        const cdem::study::CollectOutcome out = cdem::study::collect(dir);
        std::printf("collected %lld of %lld realisations: %s\n", static_cast<long long>(out.merged),
                    static_cast<long long>(out.realisations),
                    (std::filesystem::path(dir) / "study.h5").c_str());
        std::fflush(stdout);
        return report_merge("collect", dir, out.damaged, out.replaced);
    } catch (const cdem::study::StudyError& e) {
        throw BadInput(e.what());
    }
}

struct StatsArguments {
    std::string dir;
    cdem::study::AnalysisOptions options;
};

// Reads the study file, computes the statistics and writes them (study.h5 /stats, and
// STUDY_DIR/stats/: stats.json and the CSV tables). Returns the statistics.
cdem::study::StudyStats compute_and_write_stats(const StatsArguments& a, bool quiet) {
    namespace st = cdem::study;
    cdem::io::StudyData data;
    try {
        data = cdem::io::read_study_data(a.dir);
    } catch (const cdem::io::FileError& e) {
        throw BadInput(e.what());
    }
    cdem::app::ProgressBar bar("stats", quiet);
    st::StudyStats s = st::analyse(data, a.options, [&](std::size_t done, std::size_t total) {
        bar.update(static_cast<std::int64_t>(done), static_cast<std::int64_t>(total) + 1, "cells");
    });
    const std::string json = st::to_json(s);
    std::vector<cdem::io::CellStatsArrays> arrays;
    for (const st::CellStats& c : s.cells)
        arrays.push_back(c.arrays);
    cdem::io::write_study_stats(data.file, json, arrays);
    const std::filesystem::path folder = data.file.parent_path() / "stats";
    st::write_csv_tables(s, folder);
    {
        std::ofstream f(folder / "stats.json");
        f << json;
        if (!f)
            throw std::runtime_error((folder / "stats.json").string() + ": cannot write");
    }
    bar.update(static_cast<std::int64_t>(s.cells.size()) + 1,
               static_cast<std::int64_t>(s.cells.size()) + 1, "written");
    return s;
}

int stats_command(const StatsArguments& a, bool json) {
    const cdem::study::StudyStats s = compute_and_write_stats(a, json);
    if (json) {
        std::cout << cdem::study::to_json(s);
        return 0;
    }
    const auto file = cdem::io::study_file_of(a.dir);
    std::cout << cdem::study::to_text(s) << "\nwritten: " << file.string() << " (/stats), "
              << (file.parent_path() / "stats").string()
              << "/{stats.json, quantities.csv, proportions.csv, comparisons.csv, "
                 "proportion_comparisons.csv, convergence.csv}\n";
    return 0;
}

// The report script: $CDEM_REPORT_SCRIPT, else the source tree's studies/report.py.
std::string report_script() {
    if (const char* env = std::getenv("CDEM_REPORT_SCRIPT"); env && *env)
        return env;
    return CDEM_SOURCE_DIR "/studies/report.py";
}

int report_command(const StatsArguments& a, const std::string& output, bool quiet) {
    const std::string script = report_script();
    if (!std::filesystem::exists(script))
        throw BadInput("the report script " + script + " does not exist (set CDEM_REPORT_SCRIPT)");
    compute_and_write_stats(a, quiet);
    const char* python_env = std::getenv("CDEM_PYTHON");
    const std::string python = python_env && *python_env ? python_env : "/usr/bin/python3";
    std::vector<std::string> args{python, script, a.dir, "-o", output};
    std::vector<char*> argv;
    for (std::string& s : args)
        argv.push_back(s.data());
    argv.push_back(nullptr);
    std::fflush(stdout);
    pid_t pid = 0;
    if (posix_spawn(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ) != 0)
        throw BadInput("cannot start " + python +
                       " for the report (python3 with matplotlib and "
                       "h5py: scripts/setup-debian.sh installs them)");
    int status = 0;
    if (waitpid(pid, &status, 0) < 0)
        throw std::runtime_error("report: lost the report process");
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        std::cerr << "error: the report script " << script << " failed (exit status "
                  << (WIFEXITED(status) ? WEXITSTATUS(status) : -1) << ")\n";
        return WIFEXITED(status) && WEXITSTATUS(status) == exit_bad_input ? exit_bad_input : 1;
    }
    return 0;
}

// `cdem run --from-study DIR --realisation K [--case C] [--variant V]`: the settings of that
// realisation, exactly as the study ran it.
cdem::RunSettings study_realisation_settings(const std::string& dir, std::int64_t realisation,
                                             const std::string& case_name,
                                             const std::string& variant) {
    namespace st = cdem::study;
    st::ResolvedStudy study;
    try {
        study = st::read_folder(dir);
    } catch (const st::StudyError& e) {
        throw BadInput(e.what());
    }
    std::vector<const st::Cell*> matches;
    for (const st::Cell& c : study.cells)
        if ((case_name.empty() || c.case_name == case_name) &&
            (variant.empty() || c.variant == variant))
            matches.push_back(&c);
    if (matches.size() != 1) {
        std::string cells;
        for (const st::Cell& c : study.cells)
            cells += " " + c.case_name + "/" + c.variant;
        throw BadInput("--from-study " + dir + ": " +
                       (matches.empty() ? std::string("no cell") : std::string("several cells")) +
                       " match --case '" + case_name + "' --variant '" + variant +
                       "'; the study's cells (case/variant):" + cells);
    }
    const st::Cell& cell = *matches.front();
    const std::int64_t most = st::most_realisations(study.definition, cell);
    if (realisation < 0 || realisation >= most)
        throw BadInput("--realisation " + std::to_string(realisation) + ": cell " + cell.case_name +
                       "/" + cell.variant + " has at most " + std::to_string(most) +
                       " realisations, 0 to " + std::to_string(most - 1));
    try {
        return st::realisation_settings(cell,
                                        st::realisation_seeds(study.definition, cell, realisation));
    } catch (const cdem::config::ConfigError& e) {
        throw BadInput(e.what());
    }
}

} // namespace

int main(int argc, char** argv) {
    // A file-size limit (ulimit -f) would kill the process with SIGXFSZ in the middle of a
    // write; ignored, the write fails with EFBIG and the error is reported like a full disk
    // (the atomic writers remove their temporary; nothing complete is lost).
    std::signal(SIGXFSZ, SIG_IGN);
    // HDF5 closes what is still open when the process exits; a file whose write failed (a full
    // disk) cannot be closed, and HDF5 1.10 crashes trying again at exit. Every file cdem opens
    // is closed by its owner (RAII), so the exit-time sweep has nothing else to do.
    H5dont_atexit();
    CLI::App app{"cdem: cohesive-beam DEM for crack initiation and propagation in heterogeneous "
                 "brittle media (MODEL.md)"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string(CDEM_VERSION));

    auto* run = app.add_subcommand(
        "run",
        "Run one specimen in uniaxial tension: elastic (E_M, nu_M) or, with loading.protocol "
        "= \"failure\", to failure (RDEF, DDZM, contact); written to HDF5 (H5MD) with an "
        "XDMF companion");
    std::string config_path, output;
    std::vector<std::string> overrides;
    bool json = false, quiet = false;
    run->add_option("config", config_path, "TOML config (see `cdem config --defaults`)")
        ->check(CLI::ExistingFile);
    run->add_option("-o,--output", output, "output HDF5 file")->required();
    run->add_option("--set", overrides,
                    "override a config key, e.g. --set solver.local_damping=0.5")
        ->take_all();
    run->add_flag("--json", json, "print the summary as JSON");
    run->add_flag("-q,--quiet", quiet, "no progress bar");
    std::string png;
    run->add_option("--png", png,
                    "loading.protocol = \"failure\": also draw the final crack pattern over the "
                    "<sigma_h>+ field to this PNG");
    std::optional<std::int64_t> run_seed;
    run->add_option("--seed", run_seed, "packing seed (overrides packing.seed)");
    std::string from_study, from_case, from_variant;
    std::int64_t from_realisation = -1;
    run->add_option("--from-study", from_study,
                    "re-run one realisation of a study folder alone, bit for bit (CONFIG is "
                    "then ignored; with --realisation, and --case/--variant when the study has "
                    "several cells)");
    run->add_option("--realisation", from_realisation, "with --from-study: the realisation id");
    run->add_option("--case", from_case, "with --from-study: the case of the cell");
    run->add_option("--variant", from_variant, "with --from-study: the variant of the cell");
    int run_threads = 1;
    run->add_option("--threads", run_threads,
                    "threads inside the run (OpenMP; worth it from about 10^5 disks): the results "
                    "are the same bytes at any count")
        ->check(CLI::Range(1, 1024));
    bool run_check_state = false;
    run->add_flag("--check-state", run_check_state,
                  "check the whole state every loading.record_every steps (finite values, bond "
                  "endpoints, no force through a broken bond; core/state_check.hpp): a "
                  "violation stops the run with exit status 1" +
                      std::string(CDEM_CHECK_STATE_DEFAULT ? " (on in this build)" : ""));

    auto* study = app.add_subcommand(
        "study", "Run a study: every realisation of its cases x variants (written out or swept) "
                 "to failure, on threads or MPI ranks (mpirun -n P cdem study ...), each recorded "
                 "crash-safe in STUDY_DIR/records/, merged into STUDY_DIR/study.h5; with "
                 "[study.precision], in rounds until each cell's targets or cap. Re-running the "
                 "same command (or --resume) runs only what is missing");
    std::string study_file, study_dir, study_shard;
    int study_threads = 0;
    bool study_force = false, study_resume = false, study_json = false, study_quiet = false;
    study->add_option("study", study_file, "study TOML ([study], [[case]], [[variant]], [[sweep]])")
        ->required()
        ->check(CLI::ExistingFile);
    study->add_option("-o,--output", study_dir, "study folder")->required();
    study
        ->add_option("--threads", study_threads,
                     "realisations run at once on this machine (default: every core)")
        ->check(CLI::Range(0, 4096));
    study->add_flag("--resume", study_resume,
                    "run only what is missing (what re-running the command does anyway)");
    study->add_option("--shard", study_shard,
                      "k/n: run only realisations whose index % n == k (job arrays without "
                      "MPI); then `cdem collect STUDY_DIR`; not with [study.precision]");
    study->add_flag("--force", study_force,
                    "replace another study (other definition hash) held by the folder");
    study->add_flag("--json", study_json, "print the outcome as JSON");
    bool study_check_state = false;
    study->add_flag("--check-state", study_check_state,
                    "whole-state checks in every realisation (see run --check-state); a "
                    "violation is recorded as the realisation's error");
    study->add_flag("-q,--quiet", study_quiet, "no progress");

    auto* collect = app.add_subcommand(
        "collect", "Merge a study folder's records into STUDY_DIR/study.h5 (idempotent: after "
                   "shards, or to look at a study in progress)");
    std::string collect_dir;
    collect->add_option("study_dir", collect_dir, "study folder")
        ->required()
        ->check(CLI::ExistingDirectory);

    StatsArguments stats_arguments;
    auto add_stats_options = [&](CLI::App* c) {
        c->add_option("study_dir", stats_arguments.dir, "study folder (or its study.h5)")
            ->required()
            ->check(CLI::ExistingPath);
        c->add_option("--level", stats_arguments.options.level,
                      "confidence level of every interval")
            ->capture_default_str()
            ->check(CLI::Range(0.5, 0.999));
        c->add_option("--resamples", stats_arguments.options.resamples,
                      "bootstrap resamples (intervals, goodness of fit)")
            ->capture_default_str()
            ->check(CLI::Range(100, 1000000));
        c->add_option("--seed", stats_arguments.options.seed, "seed of the bootstrap streams")
            ->capture_default_str();
        c->add_option("--precision", stats_arguments.options.relative_half_width,
                      "relative half-width of the mean's interval the realisations needed aim at")
            ->capture_default_str()
            ->check(CLI::Range(0.001, 1.0));
        c->add_option("--proportion-precision", stats_arguments.options.proportion_half_width,
                      "half-width of a proportion's interval the realisations needed aim at")
            ->capture_default_str()
            ->check(CLI::Range(0.001, 0.5));
        c->add_option("--map-columns", stats_arguments.options.map_columns,
                      "damage-map cells across the specimen's width")
            ->capture_default_str()
            ->check(CLI::Range(1, 4096));
    };
    auto* stats = app.add_subcommand(
        "stats", "Statistics of a study across its realisations: per case/variant the "
                 "distributions (summary, bootstrap CIs, Weibull/normal/log-normal fits), the "
                 "debonding-matrix competition (first mechanism, energy partition, debonded "
                 "fractions, crack path along the interfaces), crack angles, damage maps, "
                 "convergence, variance shares, comparisons between arrangements and "
                 "interfaces, and the two-factor view; tables on the terminal, written to "
                 "study.h5 (/stats) and STUDY_DIR/stats/ (JSON, CSV)");
    add_stats_options(stats);
    bool stats_json = false;
    stats->add_flag("--json", stats_json, "print stats.json instead of the tables");

    auto* report = app.add_subcommand(
        "report", "The HTML report of a study (figures by matplotlib): `cdem stats`, then "
                  "REPORT_DIR/index.html with its figures, opened offline in a browser");
    add_stats_options(report);
    std::string report_dir;
    bool report_quiet = false;
    report->add_option("-o,--output", report_dir, "report folder")->required();
    report->add_flag("-q,--quiet", report_quiet, "no progress");

    auto* pack = app.add_subcommand(
        "pack", "Generate a Lubachevsky-Stillinger packing (with holes and fibres), bond it, "
                "print its quality report and write it to HDF5 (H5MD) with an XDMF companion");
    std::string pack_config, pack_output;
    std::vector<std::string> pack_overrides;
    std::optional<std::int64_t> pack_seed;
    bool pack_json = false;
    pack->add_option("config", pack_config, "TOML config ([packing], [fibres], [hole], [bonding])")
        ->required()
        ->check(CLI::ExistingFile);
    pack->add_option("-o,--output", pack_output, "output HDF5 file")->required();
    pack->add_option("--seed", pack_seed, "packing seed (overrides packing.seed)");
    pack->add_option("--set", pack_overrides, "override a config key")->take_all();
    pack->add_flag("--json", pack_json, "print the quality report as JSON");

    auto* calibrate = app.add_subcommand(
        "calibrate", "Calibrate a phase's beam parameters (r_mu, E_mu, sigma_f^mu) to target E, "
                     "nu and tensile strength over K packings (MODEL.md §5); writes a material "
                     "file that runs load with [matrix] file = ..., and the curves f, g to HDF5");
    std::string calibrate_config, calibrate_output, calibrate_curves, calibrate_name;
    std::vector<std::string> calibrate_overrides;
    bool calibrate_json = false, calibrate_quiet = false;
    calibrate->add_option("config", calibrate_config, "TOML config ([calibration], [packing])")
        ->required()
        ->check(CLI::ExistingFile);
    calibrate->add_option("-o,--output", calibrate_output, "material file to write (TOML)")
        ->required();
    calibrate->add_option("--curves", calibrate_curves,
                          "HDF5 file for the curves (default: the output with extension .h5)");
    calibrate->add_option("--name", calibrate_name, "material name (default: the output's stem)");
    calibrate->add_option("--set", calibrate_overrides, "override a config key")->take_all();
    calibrate->add_flag("--json", calibrate_json, "print the result as JSON");
    calibrate->add_flag("-q,--quiet", calibrate_quiet, "no progress bar");

    auto* validate = app.add_subcommand(
        "validate", "Run the analytic verification cases and compare with their references");
    std::vector<std::string> names;
    validate->add_option("names", names, "cases to run (default: all)");
    bool validate_json = false;
    validate->add_flag("--json", validate_json, "print a JSON list of results");
    bool list = false;
    validate->add_flag("--list", list, "list the cases and exit");
    bool full = false;
    validate->add_flag("--full", full,
                       "the issue's full sizes (10^4-disk packings; the shipped materials of "
                       "configs/materials/, run from the repository root) instead of CI's "
                       "reduced ones");
    std::int64_t realisations = 0;
    validate
        ->add_option("--realisations", realisations,
                     "quasi_static_agreement: realisations per case (default 10, 20 with "
                     "--full), to cut a --full run to the time it has")
        ->check(CLI::PositiveNumber);
    double explicit_slowdown = 0.0; // not given: the size's own (core/verification.hpp)
    validate
        ->add_option("--explicit-slowdown", explicit_slowdown,
                     "quasi_static_agreement: the explicit runs load this many times more "
                     "slowly (loading.duration times it; default 2 at CI size, 1 with --full: "
                     "the cases' own rate): a slower explicit run is closer to the quasi-static "
                     "limit, and longer")
        ->check(CLI::Range(1.0, 100.0));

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
        if (*run) {
            cdem::parallel::set_threads(run_threads);
            if (!from_study.empty()) {
                if (!config_path.empty() || run_seed || !overrides.empty())
                    throw BadInput("--from-study takes the realisation's config from the study "
                                   "folder: give no CONFIG, --seed or --set");
                if (from_realisation < 0)
                    throw BadInput("--from-study needs --realisation K");
                check_output_folder(output);
                if (!png.empty())
                    check_output_folder(png);
                cdem::RunSettings s = study_realisation_settings(from_study, from_realisation,
                                                                 from_case, from_variant);
                s.solver.check_state = s.solver.check_state || run_check_state;
                return failure_command(s, make_specimen(s), output, png, json, quiet);
            }
            if (config_path.empty())
                throw BadInput("run: a CONFIG file is required (or --from-study DIR)");
            if (run_seed)
                overrides.push_back("packing.seed=" + std::to_string(*run_seed));
            return run_command(config_path, output, overrides, json, quiet, png, run_check_state);
        }
        if (*study) {
            (void)study_resume; // the default behaviour; the flag says so on the command line
            return study_command(study_file, study_dir, study_threads, study_force, study_shard,
                                 study_json, study_quiet, study_check_state);
        }
        if (*collect)
            return collect_command(collect_dir);
        if (*stats)
            return stats_command(stats_arguments, stats_json);
        if (*report)
            return report_command(stats_arguments, report_dir, report_quiet);
        if (*pack)
            return pack_command(pack_config, pack_output, pack_overrides, pack_seed, pack_json);
        if (*calibrate) {
            std::string command_line = "cdem";
            for (int a = 1; a < argc; ++a)
                command_line += std::string(" ") + argv[a];
            return calibrate_command(calibrate_config, calibrate_output, calibrate_curves,
                                     calibrate_name, calibrate_overrides, calibrate_json,
                                     calibrate_quiet, command_line);
        }
        if (*validate) {
            if (list) {
                for (const auto& c : cdem::verification_cases(cdem::config::defaults()))
                    std::printf("%-18s %s\n", c.name.c_str(), c.description.c_str());
                return 0;
            }
            return validate_command(names, validate_json, full, realisations, explicit_slowdown);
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
    } catch (const BadInput& e) {
        std::cerr << "error: " << e.what() << "\n";
        return exit_bad_input;
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
