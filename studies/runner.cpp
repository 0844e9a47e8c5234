#include "runner.hpp"

#include "config/keys.hpp"
#include "config/load.hpp"
#include "core/fracture.hpp"
#include "core/specimen.hpp"
#include "io/packing_file.hpp"
#include "io/study_reader.hpp"

#include <Eigen/Core>
#include <boost/version.hpp>
#include <hdf5.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <ctime>
#include <fstream>
#include <sstream>
#include <thread>

#ifndef CDEM_VERSION
#define CDEM_VERSION "unknown"
#endif
#ifndef CDEM_GIT_COMMIT
#define CDEM_GIT_COMMIT "unknown"
#endif
#ifndef CDEM_BUILD_FLAGS
#define CDEM_BUILD_FLAGS "unknown"
#endif

namespace cdem::study {

namespace fs = std::filesystem;

namespace {

constexpr const char* definition_file = "study.toml";
constexpr const char* started_file = "started";

std::string read_text(const fs::path& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// Written whole or not at all (temporary + rename), as the records.
void write_text(const fs::path& path, const std::string& text) {
    const fs::path partial = path.string() + ".partial";
    {
        std::ofstream out(partial);
        out << text;
        out.flush();
        if (!out)
            throw StudyError("cannot write " + partial.string());
    }
    fs::rename(partial, path);
}

std::string utc_now() {
    const std::time_t t = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char out[32];
    std::strftime(out, sizeof out, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return out;
}

std::string host_name() {
    char name[256] = {};
    if (gethostname(name, sizeof name - 1) != 0)
        return "unknown";
    return name;
}

// Renames a damaged record to PATH.corrupt, or PATH.2.corrupt, ... (the first name free: an
// earlier one set aside is kept); returns the new name, empty when it cannot be renamed.
std::string set_aside(const fs::path& path) {
    for (int k = 1; k < 1000; ++k) {
        char suffix[24];
        std::snprintf(suffix, sizeof suffix, k == 1 ? ".corrupt" : ".%d.corrupt", k);
        const fs::path aside = path.string() + suffix;
        std::error_code error;
        if (fs::exists(aside, error) || error)
            continue;
        fs::rename(path, aside, error);
        return error ? std::string() : aside.string();
    }
    return "";
}

// Thrown from the progress callback when a realisation's time limit is reached.
struct TimeLimitReached {};

} // namespace

std::mutex& hdf5_lock() {
    static std::mutex m;
    return m;
}

void prepare_folder(const ResolvedStudy& study, const fs::path& dir, bool force) {
    std::error_code error;
    if (fs::exists(dir) && !fs::is_directory(dir))
        throw StudyError("-o " + dir.string() + ": exists and is not a folder");
    const fs::path definition = dir / definition_file;
    if (fs::exists(definition)) {
        const std::string held = read_text(definition);
        if (held == study.text)
            return;
        std::string other = "another study";
        try {
            const ResolvedStudy h = read_definition(held, definition.string());
            other = "study '" + h.definition.name + "' (hash " + h.hash + ")";
        } catch (const StudyError& e) {
            // Damaged, not another study's: --force would remove records that may be this
            // study's.
            if (!force)
                throw StudyError(std::string(e.what()) +
                                 ". Restore it (from study.h5, or from a copy) to resume; "
                                 "--force starts the folder over, removing its records");
        }
        if (!force)
            throw StudyError(dir.string() + " holds " + other + ", not '" + study.definition.name +
                             "' (hash " + study.hash + ") from " + study.source +
                             ": choose another folder, or pass --force to replace it");
        fs::remove_all(dir / "records", error);
        fs::remove(dir / "study.h5", error);
        fs::remove(dir / started_file, error);
    } else if (fs::exists(dir) && !fs::is_empty(dir) && !force) {
        throw StudyError(dir.string() + " is not empty and holds no study (no " +
                         std::string(definition_file) +
                         "): choose an empty or new folder, or pass --force");
    }
    fs::create_directories(dir / "records", error);
    if (error)
        throw StudyError("cannot create " + (dir / "records").string() + ": " + error.message());
    for (const Cell& c : study.cells)
        fs::create_directories(dir / "records" / c.case_name / c.variant);
    if (!fs::exists(dir / started_file))
        write_text(dir / started_file, utc_now() + "\n");
    write_text(definition, study.text);
}

ResolvedStudy read_folder(const fs::path& dir) {
    const fs::path definition = dir / definition_file;
    std::error_code error;
    if (!fs::exists(dir, error))
        throw StudyError(dir.string() + ": no such folder");
    if (!fs::is_directory(dir, error))
        throw StudyError(dir.string() + ": not a folder (a study folder holds " +
                         std::string(definition_file) + ", records/ and study.h5)");
    if (!fs::is_regular_file(definition, error))
        throw StudyError(dir.string() + ": not a study folder (no " + std::string(definition_file) +
                         "; `cdem study STUDY.toml -o " + dir.string() + "` makes one)");
    // The reader every config goes through: bounded (a definition longer than
    // config::max_file_bytes is not one), and it names the file when it cannot be read.
    std::string text;
    try {
        text = config::read_text(definition, "study folder's definition");
    } catch (const config::ConfigError& e) {
        throw StudyError(e.what());
    }
    if (text.empty())
        throw StudyError(definition.string() + ": empty (a study folder's definition, cut short?)");
    if (text.find('\0') != std::string::npos)
        throw StudyError(definition.string() + ": not a text file (damaged?)");
    return read_definition(text, definition.string());
}

std::vector<WorkItem> pending(const ResolvedStudy& study, const fs::path& dir, int shard,
                              int shards) {
    std::vector<WorkItem> out;
    std::int64_t global = 0;
    for (std::size_t c = 0; c < study.cells.size(); ++c) {
        const Cell& cell = study.cells[c];
        for (std::int64_t r = 0; r < study.definition.realisations; ++r, ++global) {
            if (global % shards != shard)
                continue;
            const fs::path path = dir / record_path(cell, r);
            io::RecordCheck check;
            {
                const std::lock_guard lock(hdf5_lock());
                check = io::check_record(path, study.hash, cell.case_name, cell.variant, r);
            }
            if (check.valid)
                continue;
            if (check.reason != "missing") {
                const std::string aside = set_aside(path);
                if (aside.empty()) {
                    std::fprintf(stderr,
                                 "study: %s: %s; it cannot be set aside (renamed), so it is left "
                                 "as it is and not run again\n",
                                 path.c_str(), check.reason.c_str());
                    continue;
                }
                std::fprintf(stderr, "study: %s: %s; set aside as %s, to be run again\n",
                             path.c_str(), check.reason.c_str(), aside.c_str());
            }
            out.push_back({c, r});
        }
    }
    return out;
}

std::int64_t shard_size(const ResolvedStudy& study, int shard, int shards) {
    const std::int64_t total =
        static_cast<std::int64_t>(study.cells.size()) * study.definition.realisations;
    return total / shards + (shard < total % shards ? 1 : 0);
}

io::RecordStamp run_realisation(const ResolvedStudy& study, const WorkItem& item,
                                const fs::path& dir) {
    const Cell& cell = study.cells[item.cell];
    const RealisationSeeds seeds =
        realisation_seeds(study.definition, cell.case_name, cell.variant, item.realisation);
    io::RecordStamp stamp;
    stamp.study_hash = study.hash;
    stamp.case_name = cell.case_name;
    stamp.variant = cell.variant;
    stamp.realisation = item.realisation;
    stamp.packing_seed = seeds.packing;
    stamp.fibre_seed = seeds.fibre_layout;
    stamp.host = host_name();
    const fs::path path = dir / record_path(cell, item.realisation);
    const auto start = std::chrono::steady_clock::now();
    const auto elapsed = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    std::string resolved = cell.config_toml;
    FractureResult result;
    bool ran = false;
    try {
        RunSettings settings = realisation_settings(cell, seeds);
        resolved = config::to_toml(settings, false);
        settings.solver.check_state = settings.solver.check_state || study.check_state;
        const double limit = study.definition.time_limit;
        result =
            run_to_failure(settings, build_specimen(settings), [&](std::int64_t, std::int64_t) {
                if (limit > 0.0 && elapsed() > limit)
                    throw TimeLimitReached{};
            });
        stamp.status = result.report.status;
        stamp.message = result.report.message;
        ran = true;
    } catch (const TimeLimitReached&) {
        stamp.status = "time_limit";
        stamp.message = "stopped after study.time_limit = " +
                        config::format_number(study.definition.time_limit) + " s";
    } catch (const std::exception& e) {
        stamp.status = "error";
        stamp.message = e.what();
    }
    stamp.run_time = elapsed();
    const std::lock_guard lock(hdf5_lock());
    if (ran)
        io::write_record(path, resolved, result, stamp);
    else
        io::write_failed_record(path, resolved, stamp);
    return stamp;
}

namespace {
bool ended_normally(const std::string& status) {
    return status == "failed" || status == "max_strain";
}
} // namespace

StudyOutcome run_study(const ResolvedStudy& study, const fs::path& dir, const RunOptions& options,
                       const ProgressFn& progress) {
    const auto start = std::chrono::steady_clock::now();
    StudyOutcome out;
    out.realisations =
        static_cast<std::int64_t>(study.cells.size()) * study.definition.realisations;
    const std::vector<WorkItem> work = pending(study, dir, options.shard, options.shards);
    out.already =
        shard_size(study, options.shard, options.shards) - static_cast<std::int64_t>(work.size());
    int threads = options.threads > 0 ? options.threads
                                      : static_cast<int>(std::thread::hardware_concurrency());
    threads = std::max(1, std::min<int>(threads, static_cast<int>(work.size())));
    std::atomic<std::size_t> next{0};
    std::mutex progress_lock;
    Progress p{0, static_cast<std::int64_t>(work.size()), 0};
    std::exception_ptr fatal;
    if (progress)
        progress(p);
    auto worker = [&] {
        for (;;) {
            const std::size_t k = next.fetch_add(1);
            if (k >= work.size())
                return;
            try {
                const io::RecordStamp s = run_realisation(study, work[k], dir);
                const std::lock_guard lock(progress_lock);
                ++p.done;
                p.failed += !ended_normally(s.status);
                out.busy_seconds += s.run_time;
                if (progress)
                    progress(p);
            } catch (...) {
                // The record could not be written (disk full, folder gone): an error of the
                // study; the other threads finish what they hold.
                const std::lock_guard lock(progress_lock);
                if (!fatal)
                    fatal = std::current_exception();
                next = work.size();
                return;
            }
        }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t)
        pool.emplace_back(worker);
    worker();
    for (auto& t : pool)
        t.join();
    if (fatal)
        std::rethrow_exception(fatal);
    out.ran = p.done;
    out.failed = p.failed;
    if (options.shards == 1) {
        CollectOutcome merged = collect(dir);
        out.merged = merged.merged;
        out.damaged = std::move(merged.damaged);
        out.replaced = std::move(merged.replaced);
    }
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
}

std::vector<std::pair<std::string, std::string>> provenance(const ResolvedStudy& study,
                                                            const fs::path& dir) {
    unsigned major = 0, minor = 0, release = 0;
    H5get_libversion(&major, &minor, &release);
    std::string started = read_text(dir / started_file);
    if (!started.empty() && started.back() == '\n')
        started.pop_back();
    return {
        {"cdem_version", CDEM_VERSION},
        {"git_commit", CDEM_GIT_COMMIT},
        {"compiler", std::string(
#if defined(__clang__)
                         "clang "
#elif defined(__GNUC__)
                         "gcc "
#endif
                         ) +
                         __VERSION__},
        {"build_flags", CDEM_BUILD_FLAGS},
        {"hdf5_version",
         std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(release)},
        {"boost_version", BOOST_LIB_VERSION},
        {"eigen_version", std::to_string(EIGEN_WORLD_VERSION) + "." +
                              std::to_string(EIGEN_MAJOR_VERSION) + "." +
                              std::to_string(EIGEN_MINOR_VERSION)},
        {"tomlplusplus_version", std::to_string(TOML_LIB_MAJOR) + "." +
                                     std::to_string(TOML_LIB_MINOR) + "." +
                                     std::to_string(TOML_LIB_PATCH)},
        {"study_name", study.definition.name},
        {"study_hash", study.hash},
        {"study_seed", std::to_string(study.definition.seed)},
        {"study_definition", study.text},
        {"study_source", study.source},
        {"started", started},
        {"collected", utc_now()},
        {"host", host_name()},
    };
}

CollectOutcome collect(const fs::path& dir) {
    const ResolvedStudy study = read_folder(dir);
    std::vector<io::StudyCell> cells;
    for (const Cell& c : study.cells) {
        io::StudyCell cell{c.case_name, c.variant, c.config_toml, {}, {}, {}};
        for (std::int64_t r = 0; r < study.definition.realisations; ++r) {
            const RealisationSeeds s =
                realisation_seeds(study.definition, c.case_name, c.variant, r);
            cell.records.push_back(record_path(c, r));
            cell.packing_seeds.push_back(s.packing);
            cell.fibre_seeds.push_back(s.fibre_layout);
        }
        cells.push_back(std::move(cell));
    }
    const auto p = provenance(study, dir);
    const std::lock_guard lock(hdf5_lock());
    CollectOutcome out;
    // study.h5 is collect's own product, rebuilt from the records: one that does not read is
    // replaced (nothing in it is lost: `cdem stats` recomputes /stats), and said so.
    const fs::path file = dir / "study.h5";
    std::error_code error;
    if (fs::exists(file, error)) {
        try {
            (void)io::read_study_data(file);
        } catch (const io::FileError& e) {
            out.replaced = e.what();
        }
    }
    io::MergeOutcome merged = io::write_study_file(dir, cells, study.hash, p);
    out.merged = merged.merged;
    out.damaged = std::move(merged.damaged);
    return out;
}

} // namespace cdem::study
