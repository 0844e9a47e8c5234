// Whole failure runs of configs/cases/single_fibre.toml (10⁴ disks) with the quasi-static solver
// (core/quasi_static.hpp), each linear-solver strategy, and optionally the explicit run on the
// same realisations: CSV on stdout, one line per (seed, solver). bench/quasi_static_speed.sh runs
// it and writes bench/results/<machine>-quasi-static.csv. Times are wall clock on one thread,
// the specimen's packing not included (it is the same for both solvers).
//
//   cdem_quasi_static_speed [--seeds N] [--first S] [--disks N] [--explicit] [--solvers a,b]
//                           [--orderings nested_dissection,amd] [--repeats N]
// --repeats runs every (seed, solver, ordering) and the explicit run N times, one line each, for
// medians on a shared machine.
#include "config/load.hpp"
#include "core/fracture.hpp"
#include "core/quasi_static.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <string>
#include <vector>

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

} // namespace

int main(int argc, char** argv) {
    int seeds = 3, first = 1, disks = 0, repeats = 1;
    bool explicit_run = false;
    const std::vector<cdem::LinearSolver> every_solver{
        cdem::LinearSolver::ldlt_update, cdem::LinearSolver::ldlt, cdem::LinearSolver::llt,
        cdem::LinearSolver::stale_ldlt, cdem::LinearSolver::cg};
    std::vector<cdem::LinearSolver> solvers{cdem::LinearSolver::ldlt_update,
                                            cdem::LinearSolver::ldlt};
    std::vector<cdem::FillOrdering> orderings{cdem::FillOrdering::nested_dissection};
    // the names of a comma-separated list that match one of `names`
    auto parse = [](std::string list, const auto& all, auto name_of) {
        std::vector<std::decay_t<decltype(all.front())>> out;
        list += ",";
        for (std::size_t at = 0, comma; (comma = list.find(',', at)) != std::string::npos;
             at = comma + 1)
            for (const auto c : all)
                if (list.substr(at, comma - at) == name_of(c))
                    out.push_back(c);
        return out;
    };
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
        else if (a == "--repeats")
            repeats = value();
        else if (a == "--solvers")
            solvers = parse(k + 1 < argc ? argv[++k] : "", every_solver, cdem::linear_solver_name);
        else if (a == "--orderings")
            orderings = parse(k + 1 < argc ? argv[++k] : "",
                              std::vector<cdem::FillOrdering>{cdem::FillOrdering::nested_dissection,
                                                              cdem::FillOrdering::amd},
                              cdem::fill_ordering_name);
        else {
            std::fprintf(stderr, "unknown argument %s\n", a.c_str());
            return 2;
        }
    }
    std::printf(
        "seed,disks,solver,ordering,seconds_to_initiation,seconds_total,cpu_seconds_to_initiation,"
        "cpu_seconds_total,rounds,solves,"
        "factorisations,iterations,factor_nonzeros,factor_flops,largest_correction,"
        "first_failure_load,peak_load,initiation_x,initiation_y,status\n");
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
        for (int repeat = 0; repeat < repeats; ++repeat)
            for (const auto ordering : orderings)
                for (const auto solver : solvers) {
                    cdem::QuasiStaticOptions options;
                    options.solver = solver;
                    options.ordering = ordering;
                    cdem::QuasiStaticStats stats;
                    const char* name = cdem::linear_solver_name(solver);
                    const char* order = solver == cdem::LinearSolver::cg
                                            ? "none"
                                            : cdem::fill_ordering_name(ordering);
                    const auto t = std::chrono::steady_clock::now();
                    const std::clock_t cpu = std::clock();
                    try {
                        const auto r = cdem::run_quasi_static(s, specimen, {}, options, &stats);
                        const double total = seconds_since(t);
                        const double cpu_total =
                            static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC;
                        std::printf(
                            "%d,%ld,%s,%s,%.4f,%.4f,%.4f,%.4f,%lld,%lld,%lld,%lld,%lld,%.4g,%lld,"
                            "%.9g,%.9g,%.9g,%.9g,%s\n",
                            seed, n, name, order, stats.seconds_to_initiation, total,
                            stats.cpu_seconds_to_initiation, cpu_total,
                            static_cast<long long>(stats.rounds),
                            static_cast<long long>(stats.solves),
                            static_cast<long long>(stats.factorisations),
                            static_cast<long long>(stats.iterations),
                            static_cast<long long>(stats.factor_nonzeros), stats.factor_flops,
                            static_cast<long long>(stats.largest_correction),
                            r.report.first_matrix_failure_load, r.report.peak_load,
                            r.report.initiation_x, r.report.initiation_y, r.report.status.c_str());
                    } catch (const std::exception& e) {
                        // a strategy that fails is a result too: its line says why
                        std::printf("%d,%ld,%s,%s,,%.4f,,,,,,,,,,,,,,\"error: %s\"\n", seed, n,
                                    name, order, seconds_since(t), e.what());
                    }
                    std::fflush(stdout);
                }
        for (int repeat = 0; repeat < (explicit_run ? repeats : 0); ++repeat) {
            const auto t = std::chrono::steady_clock::now();
            const std::clock_t cpu = std::clock();
            const auto r = cdem::run_to_failure(s, specimen);
            const double total = seconds_since(t);
            const double cpu_total = static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC;
            // The explicit run's time to its first event, from the share of its steps: its steps
            // cost about the same before and after the first failure.
            const double share = r.events.empty() ? 1.0
                                                  : static_cast<double>(r.events.front().step) /
                                                        static_cast<double>(r.report.steps);
            std::printf("%d,%ld,explicit,none,%.4f,%.4f,%.4f,%.4f,%lld,0,0,0,0,0,0,%.9g,%.9g,%.9g,"
                        "%.9g,%s\n",
                        seed, n, share * total, total, share * cpu_total, cpu_total,
                        static_cast<long long>(r.report.steps), r.report.first_matrix_failure_load,
                        r.report.peak_load, r.report.initiation_x, r.report.initiation_y,
                        r.report.status.c_str());
            std::fflush(stdout);
        }
    }
}
