// Whole failure runs of configs/cases/single_fibre.toml (10⁴ disks) with the quasi-static solver
// (core/quasi_static.hpp), each linear-solver strategy, and optionally the explicit run on the
// same realisations: CSV on stdout, one line per (seed, solver). bench/quasi_static_speed.sh runs
// it and writes bench/results/<machine>-quasi-static.csv. Times are wall clock on one thread,
// the specimen's packing not included (it is the same for both solvers).
//
//   cdem_quasi_static_speed [--seeds N] [--first S] [--disks N] [--explicit] [--solvers a,b]
#include "config/load.hpp"
#include "core/fracture.hpp"
#include "core/quasi_static.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

} // namespace

int main(int argc, char** argv) {
    int seeds = 3, first = 1, disks = 0;
    bool explicit_run = false;
    std::vector<cdem::LinearSolver> solvers{cdem::LinearSolver::ldlt,
                                            cdem::LinearSolver::stale_ldlt, cdem::LinearSolver::cg};
    for (int k = 1; k < argc; ++k) {
        const std::string a = argv[k];
        auto value = [&] { return k + 1 < argc ? std::atoi(argv[++k]) : 0; };
        if (a == "--seeds")
            seeds = value();
        else if (a == "--first")
            first = value();
        else if (a == "--disks")
            disks = value();
        else if (a == "--explicit")
            explicit_run = true;
        else if (a == "--solvers") {
            // a comma-separated list of linear_solver_name values
            solvers.clear();
            std::string list = k + 1 < argc ? argv[++k] : "";
            list += ",";
            for (std::size_t at = 0, comma; (comma = list.find(',', at)) != std::string::npos;
                 at = comma + 1) {
                const std::string name = list.substr(at, comma - at);
                for (const auto c : {cdem::LinearSolver::stale_ldlt, cdem::LinearSolver::ldlt,
                                     cdem::LinearSolver::cg})
                    if (name == cdem::linear_solver_name(c))
                        solvers.push_back(c);
            }
        } else {
            std::fprintf(stderr, "unknown argument %s\n", a.c_str());
            return 2;
        }
    }
    std::printf("seed,disks,solver,seconds_to_initiation,seconds_total,rounds,solves,"
                "factorisations,iterations,first_failure_load,peak_load,initiation_x,"
                "initiation_y,status\n");
    for (int seed = first; seed < first + seeds; ++seed) {
        auto s = cdem::config::load_file(std::string(CDEM_SOURCE_DIR) +
                                         "/configs/cases/single_fibre.toml");
        s.packing.seed = seed;
        if (disks > 0) {
            s.fibres.radius *= std::sqrt(static_cast<double>(disks) / s.packing.disks);
            s.packing.disks = disks;
        }
        const cdem::Specimen specimen = cdem::build_specimen(s);
        const auto n = static_cast<long>(specimen.particles.size());
        for (const auto solver : solvers) {
            cdem::QuasiStaticOptions options;
            options.solver = solver;
            cdem::QuasiStaticStats stats;
            const auto t = std::chrono::steady_clock::now();
            try {
                const auto r = cdem::run_quasi_static(s, specimen, {}, options, &stats);
                const double total = seconds_since(t);
                std::printf("%d,%ld,%s,%.4f,%.4f,%lld,%lld,%lld,%lld,%.9g,%.9g,%.9g,%.9g,%s\n",
                            seed, n, cdem::linear_solver_name(solver), stats.seconds_to_initiation,
                            total, static_cast<long long>(stats.rounds),
                            static_cast<long long>(stats.solves),
                            static_cast<long long>(stats.factorisations),
                            static_cast<long long>(stats.iterations),
                            r.report.first_matrix_failure_load, r.report.peak_load,
                            r.report.initiation_x, r.report.initiation_y, r.report.status.c_str());
            } catch (const std::exception& e) {
                // a strategy that fails is a result too: its line says why
                std::printf("%d,%ld,%s,,%.4f,,,,,,,,,\"error: %s\"\n", seed, n,
                            cdem::linear_solver_name(solver), seconds_since(t), e.what());
            }
            std::fflush(stdout);
        }
        if (explicit_run) {
            const auto t = std::chrono::steady_clock::now();
            const auto r = cdem::run_to_failure(s, specimen);
            const double total = seconds_since(t);
            // The explicit run's time to its first event, from the share of its steps: its steps
            // cost about the same before and after the first failure.
            const double share = r.events.empty() ? 1.0
                                                  : static_cast<double>(r.events.front().step) /
                                                        static_cast<double>(r.report.steps);
            std::printf("%d,%ld,explicit,%.4f,%.4f,%lld,0,0,0,%.9g,%.9g,%.9g,%.9g,%s\n", seed, n,
                        share * total, total, static_cast<long long>(r.report.steps),
                        r.report.first_matrix_failure_load, r.report.peak_load,
                        r.report.initiation_x, r.report.initiation_y, r.report.status.c_str());
            std::fflush(stdout);
        }
    }
}
