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

#include <chrono>
#include <condition_variable>
#include <ctime>
#include <deque>
#include <fstream>
#include <map>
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

RoundPlan::RoundPlan(const ResolvedStudy& study, HasRecord has_record, ReadSummary read_summary)
    : study_(study), has_record_(std::move(has_record)), read_summary_(std::move(read_summary)),
      cells_(study.cells.size()), summaries_(study.cells.size()), valid_(study.cells.size()) {
    for (std::size_t c = 0; c < study.cells.size(); ++c)
        cells_[c].count = first_round(study.definition, study.cells[c]);
}

std::vector<WorkItem> RoundPlan::missing(std::size_t cell, std::int64_t from) {
    CellState& s = cells_[cell];
    valid_[cell].resize(static_cast<std::size_t>(s.count), 0);
    summaries_[cell].resize(static_cast<std::size_t>(s.count));
    std::vector<WorkItem> out;
    for (std::int64_t r = from; r < s.count; ++r) {
        const bool valid = has_record_(cell, r);
        valid_[cell][static_cast<std::size_t>(r)] = valid;
        if (!valid)
            out.push_back({cell, r});
    }
    s.outstanding = static_cast<std::int64_t>(out.size());
    return out;
}

std::vector<WorkItem> RoundPlan::start() {
    std::vector<WorkItem> out;
    for (std::size_t c = 0; c < cells_.size(); ++c) {
        std::vector<WorkItem> items = missing(c, 0);
        if (items.empty())
            items = next_rounds(c);
        out.insert(out.end(), items.begin(), items.end());
    }
    return out;
}

std::vector<WorkItem> RoundPlan::recorded(const WorkItem& item) {
    CellState& s = cells_[item.cell];
    valid_[item.cell][static_cast<std::size_t>(item.realisation)] = 1;
    return --s.outstanding > 0 ? std::vector<WorkItem>{} : next_rounds(item.cell);
}

// The cell's current round is recorded whole: decide, and go through the rounds that follow
// until one has realisations to run (a resumed study finds later rounds recorded) or it stops.
std::vector<WorkItem> RoundPlan::next_rounds(std::size_t cell) {
    CellState& s = cells_[cell];
    for (;;) {
        const std::int64_t from = s.count;
        decide(cell);
        if (!s.open)
            return {};
        std::vector<WorkItem> items = missing(cell, from);
        if (!items.empty())
            return items;
    }
}

namespace {

bool ended_normally(const std::string& status) {
    return status == "failed" || status == "max_strain";
}

// The columns of the summaries, a value per summary (NaN or "" where one lacks the column).
std::pair<NumberColumns, TextColumns> columns_of(const std::vector<const io::RecordSummary*>& s) {
    NumberColumns numbers;
    TextColumns texts;
    for (const io::RecordSummary* summary : s) {
        for (const auto& [name, v] : summary->numbers)
            numbers[name];
        for (const auto& [name, v] : summary->texts)
            texts[name];
    }
    for (auto& [name, column] : numbers)
        for (const io::RecordSummary* summary : s) {
            const auto v = summary->numbers.find(name);
            column.push_back(v == summary->numbers.end() ? std::numeric_limits<double>::quiet_NaN()
                                                         : v->second);
        }
    for (auto& [name, column] : texts)
        for (const io::RecordSummary* summary : s) {
            const auto v = summary->texts.find(name);
            column.push_back(v == summary->texts.end() ? std::string() : v->second);
        }
    return {std::move(numbers), std::move(texts)};
}

} // namespace

std::vector<QuantityPrecision> RoundPlan::precision(std::size_t cell) {
    if (!study_.definition.precision)
        return {};
    std::vector<const io::RecordSummary*> ran;
    for (std::size_t r = 0; r < valid_[cell].size(); ++r) {
        if (!valid_[cell][r])
            continue;
        std::optional<io::RecordSummary>& summary = summaries_[cell][r];
        if (!summary)
            summary = read_summary_(cell, static_cast<std::int64_t>(r));
        if (ended_normally(summary->stamp.status))
            ran.push_back(&*summary);
    }
    const auto [numbers, texts] = columns_of(ran);
    std::vector<QuantityPrecision> out = precision_of(*study_.definition.precision, numbers, texts);
    // A name no record of the cell has is a mistake of the study file: said when the first
    // round of a cell with a realisation that ran is recorded, before more rounds run.
    for (const QuantityPrecision& q : out)
        if (!ran.empty() && !q.found) {
            std::string columns;
            for (const auto& [name, v] : numbers)
                columns += (columns.empty() ? "" : ", ") + name;
            std::string text_columns;
            for (const auto& [name, v] : texts)
                text_columns += (text_columns.empty() ? "" : ", ") + name;
            const Cell& c = study_.cells[cell];
            throw StudyError(study_.source + ": study.precision.quantities: \"" + q.name +
                             "\": " + q.problem + " in the records of cell " + c.case_name + "/" +
                             c.variant + "; accepted: a numeric column (" + columns +
                             ") or \"column=value\" of a text column (" + text_columns + ")");
        }
    return out;
}

void RoundPlan::decide(std::size_t cell) {
    CellState& s = cells_[cell];
    const StudyDefinition& d = study_.definition;
    if (!sized_by_precision(d, study_.cells[cell])) {
        s.open = false;
        return;
    }
    const std::vector<QuantityPrecision> p = precision(cell);
    const bool none_ran =
        std::all_of(p.begin(), p.end(), [](const QuantityPrecision& q) { return !q.found; });
    if (all_reached(p))
        s.stopped = "targets_reached";
    else if (s.count >= d.precision->max_realisations)
        s.stopped = "max_realisations";
    else if (none_ran)
        s.stopped = "none_ran"; // more of the same would not run either
    if (!s.stopped.empty()) {
        s.open = false;
        return;
    }
    s.count = std::min(s.count + d.precision->round, d.precision->max_realisations);
    ++s.round;
}

std::int64_t RoundPlan::most_rounds() const {
    const StudyDefinition& d = study_.definition;
    if (!d.precision)
        return 1;
    const std::int64_t more = d.precision->max_realisations - d.realisations;
    return 1 + (more + d.precision->round - 1) / d.precision->round;
}

std::int64_t RoundPlan::current_round() const {
    std::int64_t open = 0, last = 1;
    for (const CellState& s : cells_) {
        last = std::max(last, s.round);
        if (s.open)
            open = std::max(open, s.round);
    }
    return open > 0 ? open : last;
}

std::int64_t RoundPlan::realisations() const {
    std::int64_t n = 0;
    for (const CellState& s : cells_)
        n += s.count;
    return n;
}

void check_options(const ResolvedStudy& study, const RunOptions& options) {
    if (study.definition.precision && options.shards > 1)
        throw StudyError("--shard " + std::to_string(options.shard) + "/" +
                         std::to_string(options.shards) + ": " + study.source +
                         " sizes its cells by a precision target ([study.precision]), in rounds "
                         "decided from every realisation's result, which a shard does not see: "
                         "run it whole, on threads or MPI ranks (mpirun -n P cdem study ...)");
}

namespace {

// The global index of the first realisation of each cell (a study of fixed counts: the cells one
// after another), and the total.
std::vector<std::int64_t> cell_offsets(const ResolvedStudy& study) {
    std::vector<std::int64_t> offsets{0};
    for (const Cell& c : study.cells)
        offsets.push_back(offsets.back() + first_round(study.definition, c));
    return offsets;
}

// Whether a record is valid; a damaged one is set aside (renamed) to be run again, or, when it
// cannot be, left as it is and taken as recorded (never overwritten; collect reports it).
bool check_or_set_aside(const ResolvedStudy& study, const fs::path& dir, const Cell& cell,
                        std::int64_t r) {
    const fs::path path = dir / record_path(cell, r);
    io::RecordCheck check;
    {
        const std::lock_guard lock(hdf5_lock());
        check = io::check_record(path, study.hash, cell.case_name, cell.variant, r);
    }
    if (check.valid || check.reason == "missing")
        return check.valid;
    const std::string aside = set_aside(path);
    if (aside.empty()) {
        std::fprintf(stderr,
                     "study: %s: %s; it cannot be set aside (renamed), so it is left as it is and "
                     "not run again\n",
                     path.c_str(), check.reason.c_str());
        return true;
    }
    std::fprintf(stderr, "study: %s: %s; set aside as %s, to be run again\n", path.c_str(),
                 check.reason.c_str(), aside.c_str());
    return false;
}

} // namespace

RoundPlan study_plan(const ResolvedStudy& study, const fs::path& dir, int shard, int shards,
                     std::int64_t* found) {
    const std::vector<std::int64_t> offsets = cell_offsets(study);
    return RoundPlan(
        study,
        [&study, dir, shard, shards, offsets, found](std::size_t c, std::int64_t r) {
            if ((offsets[c] + r) % shards != shard)
                return true;
            const bool valid = check_or_set_aside(study, dir, study.cells[c], r);
            *found += valid;
            return valid;
        },
        [&study, dir](std::size_t c, std::int64_t r) {
            const std::lock_guard lock(hdf5_lock());
            return io::read_record_summary(dir / record_path(study.cells[c], r));
        });
}

std::vector<WorkItem> pending(const ResolvedStudy& study, const fs::path& dir, int shard,
                              int shards) {
    std::int64_t found = 0;
    RoundPlan plan = study_plan(study, dir, shard, shards, &found);
    return plan.start();
}

std::int64_t shard_size(const ResolvedStudy& study, int shard, int shards) {
    const std::int64_t total = cell_offsets(study).back();
    return total / shards + (shard < total % shards ? 1 : 0);
}

io::RecordStamp run_realisation(const ResolvedStudy& study, const WorkItem& item,
                                const fs::path& dir, SpecimenCache* specimens) {
    const Cell& cell = study.cells[item.cell];
    const RealisationSeeds seeds = realisation_seeds(study.definition, cell, item.realisation);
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
        Specimen specimen = specimens ? specimens->get(settings) : build_specimen(settings);
        result = run_to_failure(settings, std::move(specimen), [&](std::int64_t, std::int64_t) {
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

// The worker pool of run_study: a queue the plan refills as cells' rounds complete.
struct Pool {
    Pool(const ResolvedStudy& s, const fs::path& d, RoundPlan& r, bool decides, const ProgressFn& f)
        : study(s), dir(d), plan(r), decide(decides), progress(f) {}

    const ResolvedStudy& study;
    const fs::path& dir;
    RoundPlan& plan;
    bool decide; // false for a shard: its counts are fixed, another shard's records unseen
    const ProgressFn& progress;
    std::deque<WorkItem> queue;
    std::size_t in_flight = 0;
    Progress p;
    double busy_seconds = 0.0;
    std::exception_ptr fatal;
    std::mutex lock;
    std::condition_variable wake;
    SpecimenCache specimens;

    void report() {
        p.total = p.done + static_cast<std::int64_t>(in_flight + queue.size());
        p.round = plan.current_round();
        if (progress)
            progress(p);
    }
    // The realisation is recorded: count it, and queue what its cell's next round brings.
    void done(const WorkItem& item, const io::RecordStamp& s) {
        ++p.done;
        p.failed += !ended_normally(s.status);
        busy_seconds += s.run_time;
        if (decide)
            for (const WorkItem& next : plan.recorded(item))
                queue.push_back(next);
    }
    void work() {
        std::unique_lock l(lock);
        for (;;) {
            // nothing queued and nothing running: no round can bring more
            wake.wait(l, [&] { return fatal || !queue.empty() || in_flight == 0; });
            if (fatal || queue.empty())
                return;
            const WorkItem item = queue.front();
            queue.pop_front();
            ++in_flight;
            l.unlock();
            io::RecordStamp s;
            std::exception_ptr error;
            try {
                s = run_realisation(study, item, dir, &specimens);
            } catch (...) {
                // the record could not be written (disk full, folder gone): an error of the
                // study; the other threads finish what they hold
                error = std::current_exception();
            }
            l.lock();
            --in_flight;
            try {
                if (!error)
                    done(item, s);
            } catch (...) {
                error = std::current_exception(); // a quantity the records do not have
            }
            if (error) {
                if (!fatal)
                    fatal = error;
                queue.clear();
            } else {
                report();
            }
            wake.notify_all();
        }
    }
};

// Threads worth starting: no more than realisations can run at once.
int pool_threads(const ResolvedStudy& study, const RunOptions& options, std::size_t queued) {
    int threads = options.threads > 0 ? options.threads
                                      : static_cast<int>(std::thread::hardware_concurrency());
    std::int64_t most = static_cast<std::int64_t>(queued);
    if (study.definition.precision)
        for (const Cell& c : study.cells)
            most = std::max(most, most_realisations(study.definition, c));
    return static_cast<int>(std::max<std::int64_t>(1, std::min<std::int64_t>(threads, most)));
}

} // namespace

StudyOutcome run_study(const ResolvedStudy& study, const fs::path& dir, const RunOptions& options,
                       const ProgressFn& progress) {
    check_options(study, options);
    const auto start = std::chrono::steady_clock::now();
    StudyOutcome out;
    std::int64_t found = 0;
    RoundPlan plan = study_plan(study, dir, options.shard, options.shards, &found);
    Pool pool(study, dir, plan, options.shards == 1, progress);
    for (const WorkItem& w : plan.start())
        pool.queue.push_back(w);
    pool.p.rounds = plan.most_rounds();
    {
        const std::lock_guard l(pool.lock);
        pool.report();
    }
    std::vector<std::thread> threads;
    for (int t = 1; t < pool_threads(study, options, pool.queue.size()); ++t)
        threads.emplace_back([&] { pool.work(); });
    pool.work();
    for (auto& t : threads)
        t.join();
    if (pool.fatal)
        std::rethrow_exception(pool.fatal);
    out.realisations = plan.realisations();
    out.already = found;
    out.ran = pool.p.done;
    out.failed = pool.p.failed;
    out.busy_seconds = pool.busy_seconds;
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

namespace {

// A precision cell's attributes in study.h5: why it stopped (or that it runs still), its rounds,
// its quantities over the realisations recorded.
io::CellPrecision cell_precision(RoundPlan& plan, std::size_t cell) {
    const RoundPlan::CellState& s = plan.cells()[cell];
    io::CellPrecision out;
    out.stopped = s.open ? "running" : s.stopped;
    out.rounds = s.round;
    for (const QuantityPrecision& q : plan.precision(cell)) {
        out.quantities.push_back(q.name);
        out.n.push_back(static_cast<std::int64_t>(q.n));
        out.reached.push_back(q.reached ? 1 : 0);
        out.estimate.push_back(q.estimate);
        out.half_width.push_back(q.half_width);
        out.target.push_back(q.target);
    }
    return out;
}

// The cells to merge: the counts the rounds decided from the records there (a record is taken
// as there when its stamp and summary read: collect changes no record), seeds and paths.
std::vector<io::StudyCell> merged_cells(const ResolvedStudy& study, const fs::path& dir) {
    std::map<std::pair<std::size_t, std::int64_t>, io::RecordSummary> read;
    RoundPlan plan(
        study,
        [&](std::size_t c, std::int64_t r) {
            const Cell& cell = study.cells[c];
            if (!sized_by_precision(study.definition, cell))
                return true; // a fixed count: the merge checks the records
            try {
                const std::lock_guard lock(hdf5_lock());
                io::RecordSummary summary = io::read_record_summary(dir / record_path(cell, r));
                const io::RecordStamp& s = summary.stamp;
                if (s.study_hash != study.hash || s.case_name != cell.case_name ||
                    s.variant != cell.variant || s.realisation != r)
                    return false;
                read[{c, r}] = std::move(summary);
                return true;
            } catch (const io::FileError&) {
                return false;
            }
        },
        [&](std::size_t c, std::int64_t r) {
            return read.at({c, r});
        });
    (void)plan.start();
    std::vector<io::StudyCell> cells;
    for (std::size_t k = 0; k < study.cells.size(); ++k) {
        const Cell& c = study.cells[k];
        io::StudyCell cell{c.case_name, c.variant,    c.config_toml,    {}, {},
                           {},          std::nullopt, c.cross_check_of, ""};
        if (!c.cross_check_of.empty())
            cell.cross_check_name = study.definition.cross_check->name;
        for (std::int64_t r = 0; r < plan.cells()[k].count; ++r) {
            const RealisationSeeds s = realisation_seeds(study.definition, c, r);
            cell.records.push_back(record_path(c, r));
            cell.packing_seeds.push_back(s.packing);
            cell.fibre_seeds.push_back(s.fibre_layout);
        }
        if (sized_by_precision(study.definition, c))
            cell.precision = cell_precision(plan, k);
        cells.push_back(std::move(cell));
    }
    return cells;
}

} // namespace

CollectOutcome collect(const fs::path& dir) {
    const ResolvedStudy study = read_folder(dir);
    const std::vector<io::StudyCell> cells = merged_cells(study, dir);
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
    for (const io::StudyCell& c : cells)
        out.realisations += static_cast<std::int64_t>(c.records.size());
    out.merged = merged.merged;
    out.damaged = std::move(merged.damaged);
    return out;
}

} // namespace cdem::study
