// Running a study: its folder, the realisations still to run, running them over threads (this
// file) or MPI ranks (mpi_runner.hpp), and the idempotent merge into study.h5.
//
// STUDY_DIR/
//   study.toml            the self-contained definition (studies/study.hpp); its hash names the
//   study started               when the folder was first prepared (provenance)
//   records/<case>/<variant>/rNNNNNN.h5 (+ .xdmf)   one per realisation, written atomically
//   study.h5              the merge (io/study_file.hpp), rewritten by every collect
//
// Nothing completed is lost by a kill: a record exists under its name only whole (write to a
// temporary, fsync, rename), and a run of the same study skips every valid record. A record that
// fails its check (cut short, corrupt, another schema version, another study's) is set aside as
// .corrupt and re-run; collect merges the valid records and reports the damaged ones.
//
// A precision study runs in rounds (RoundPlan): each cell's next round is decided from its
// records when its current round is recorded whole, so what runs depends on the results alone.
#pragma once

#include "io/study_file.hpp"
#include "specimen_cache.hpp"
#include "study.hpp"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace cdem::study {

struct WorkItem {
    std::size_t cell = 0;
    std::int64_t realisation = 0;
};

struct RunOptions {
    int threads = 0; // 0: every core
    int shard = 0, shards = 1;
    bool force = false; // replace another study in the folder
};

// Realisations done (of those this run has to do, as far as the rounds are decided), of which
// did not end normally; the highest round a cell is in, and the most rounds a cell can have (1
// and 1 without a precision target).
struct Progress {
    std::int64_t done = 0, total = 0, failed = 0;
    std::int64_t round = 1, rounds = 1;
};
using ProgressFn = std::function<void(const Progress&)>;

struct StudyOutcome {
    std::int64_t realisations = 0; // in the study
    std::int64_t already = 0;      // valid records found
    std::int64_t ran = 0;          // by this run
    std::int64_t failed = 0;       // of those: status error, unstable or time_limit
    std::int64_t merged = -1;      // valid records in study.h5; −1: not collected (a shard)
    // what the merge found damaged (a record damaged after this run checked it, or one that
    // could not be set aside), and the note on a damaged study.h5 it replaced (collect)
    std::vector<io::DamagedRecord> damaged;
    std::string replaced;
    double seconds = 0.0;      // wall time of this run
    double busy_seconds = 0.0; // sum of the realisations' run times
};

// The rounds of a study: which realisations each cell runs. A cell of fixed count (no precision
// target, or a cross-check's companion) has one round. A cell a precision target sizes starts
// with study.realisations; whenever its round is recorded whole it stops (every target reached,
// the cap reached, or none of its realisations ran to its end) or gets `round` more, ids going
// on (n, n + 1, ...). The decisions read the records only, so replayed from the records on disk
// (a resumed study, collect) they are the same; the caller serialises the calls.
class RoundPlan {
  public:
    // Whether realisation r of a cell has a valid record (a damaged one may be set aside).
    using HasRecord = std::function<bool(std::size_t cell, std::int64_t realisation)>;
    // The summary of a realisation that has a valid record.
    using ReadSummary =
        std::function<io::RecordSummary(std::size_t cell, std::int64_t realisation)>;

    struct CellState {
        std::int64_t count = 0;       // realisations 0 .. count − 1: the rounds decided so far
        std::int64_t round = 1;       // the round it is in (or stopped after)
        std::int64_t outstanding = 0; // of its current round, without a record
        bool open = true;
        std::string stopped; // why a precision cell stopped (io::CellPrecision::stopped)
    };

    RoundPlan(const ResolvedStudy& study, HasRecord has_record, ReadSummary read_summary);
    // Replays the rounds recorded whole; returns the realisations without a record of every
    // open cell's current round, in study order (cells, then realisations).
    std::vector<WorkItem> start();
    // `item` (of those returned) is recorded now: the realisations of its cell's next round
    // when this completes its round and the cell goes on. Throws StudyError when a quantity of
    // the precision target is not a column of the cell's records (checked at its first round).
    std::vector<WorkItem> recorded(const WorkItem& item);
    // The precision of a cell over its realisations recorded so far (those that ran).
    std::vector<QuantityPrecision> precision(std::size_t cell);

    [[nodiscard]] const std::vector<CellState>& cells() const { return cells_; }
    [[nodiscard]] std::int64_t most_rounds() const;
    // the highest round of an open cell (of any cell once all have stopped)
    [[nodiscard]] std::int64_t current_round() const;
    [[nodiscard]] std::int64_t realisations() const; // the sum of the counts

  private:
    std::vector<WorkItem> missing(std::size_t cell, std::int64_t from);
    std::vector<WorkItem> next_rounds(std::size_t cell);
    void decide(std::size_t cell);

    const ResolvedStudy& study_;
    HasRecord has_record_;
    ReadSummary read_summary_;
    std::vector<CellState> cells_;
    // per cell and realisation: the summary read (once), when its record is valid
    std::vector<std::vector<std::optional<io::RecordSummary>>> summaries_;
    std::vector<std::vector<char>> valid_;
};

// The plan of a run in `dir`: records checked (a damaged one set aside, to be run again) for
// shard k of n's realisations only (another shard's are taken as recorded: with shards every
// count is fixed); `found` counts the valid records met. `study` and `found` must outlive it.
RoundPlan study_plan(const ResolvedStudy& study, const std::filesystem::path& dir, int shard,
                     int shards, std::int64_t* found);

// Refuses options a study cannot take (StudyError): shards of a precision study, whose rounds
// need every shard's results.
void check_options(const ResolvedStudy& study, const RunOptions& options);

// Creates the folder and its definition, or checks that it holds this study (the hash): another
// study is refused (StudyError) unless force, which removes its records and study.h5.
void prepare_folder(const ResolvedStudy& study, const std::filesystem::path& dir, bool force);
// The study a folder holds (its study.toml); StudyError when it holds none.
ResolvedStudy read_folder(const std::filesystem::path& dir);

// The realisations without a valid record, in study order (cells, then realisations), those of
// shard k of n only (global index % n == k); of a precision study, those of each cell's current
// round (RoundPlan::start). A damaged record (io::check_record's reasons) is
// renamed rNNNNNN.h5.corrupt (rNNNNNN.h5.2.corrupt, ... if that name is taken: no earlier one is
// overwritten) and run again, with a line on stderr; one that cannot be renamed is left alone
// and not run (its bytes are never overwritten), so collect reports it.
std::vector<WorkItem> pending(const ResolvedStudy& study, const std::filesystem::path& dir,
                              int shard = 0, int shards = 1);

// How many of the study's realisations fall in shard k of n (global index % n == k; a study of
// fixed counts: cells one after another).
std::int64_t shard_size(const ResolvedStudy& study, int shard, int shards);

// Runs one realisation and writes its record. Never throws for the realisation's own failures
// (bad layout, instability, time limit, any exception): they are recorded with their status and
// message. Throws only when the record cannot be written. Its specimen comes from `specimens`
// when given (shared with the other variants on the same packing, specimen_cache.hpp), else it
// is built.
io::RecordStamp run_realisation(const ResolvedStudy& study, const WorkItem& item,
                                const std::filesystem::path& dir,
                                SpecimenCache* specimens = nullptr);

// Runs the pending realisations on threads (one realisation per thread at a time, dynamic
// order), then merges unless sharded.
StudyOutcome run_study(const ResolvedStudy& study, const std::filesystem::path& dir,
                       const RunOptions& options, const ProgressFn& progress);

// Merges the folder's records into study.h5 (rebuilt from the records: an unreadable study.h5
// is replaced, `replaced` saying what was wrong with it). A damaged record is not merged and is
// left as it is (reported in `damaged`; `cdem study` sets it aside and runs it again); a
// missing one is neither (its row says "missing").
struct CollectOutcome {
    std::int64_t realisations = 0; // in study.h5: every cell's count (precision rounds decided)
    std::int64_t merged = 0;
    std::vector<io::DamagedRecord> damaged;
    std::string replaced; // "DIR/study.h5: what was wrong"; empty if it was readable or absent
};
CollectOutcome collect(const std::filesystem::path& dir);

// The provenance attributes of study.h5: cdem version and git commit, compiler and flags,
// library versions, the definition and its hash, seed, start and collect times, host.
std::vector<std::pair<std::string, std::string>> provenance(const ResolvedStudy& study,
                                                            const std::filesystem::path& dir);

// HDF5 as Debian builds it is not thread-safe: every HDF5 call of a study holds this lock.
std::mutex& hdf5_lock();

} // namespace cdem::study
