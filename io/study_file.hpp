// The files of a study (studies/, `cdem study`, `cdem collect`): one record per realisation and
// the merged STUDY_DIR/study.h5. Names are io/layout.hpp's; the layout is documented in the
// README ("The study file").
//
// A record is written once, atomically (write-to-temporary, fsync, rename): a file under its
// final name is whole, and its stamp says which study, cell and realisation it holds. Merging is
// a pure function of the records, so `collect` can run any number of times.
#pragma once

#include "core/fracture.hpp"

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace cdem::io {

// What a record says of itself (the /study_record group).
struct RecordStamp {
    std::string study_hash, case_name, variant;
    std::int64_t realisation = 0, packing_seed = 0, fibre_seed = 0;
    // the run's report status ("failed", "max_strain", "unstable"), or "error" (the realisation
    // could not be run: its message says why) or "time_limit"
    std::string status, message;
    double run_time = 0.0; // [s] timing: differs between runs
    std::string host;      // host provenance: differs between runs
};

// A realisation that ran: the failure-run file (io/fracture_file.hpp) with the stamp.
void write_record(const std::filesystem::path& path, const std::string& resolved_toml,
                  const FractureResult& result, const RecordStamp& stamp);
// A realisation that did not run to its end: its config and stamp only.
void write_failed_record(const std::filesystem::path& path, const std::string& resolved_toml,
                         const RecordStamp& stamp);

// Whether PATH is a complete record of that study's cell and realisation; if not, why, in a few
// words: "missing", "not an HDF5 file", "truncated: N of M bytes", "schema version V, expected
// W", no stamp or an incomplete one, another study's, "realisation id mismatch: ...", "dataset
// /X unreadable (...)". Every dataset of the file is read back whole (each is checksummed), so
// a record this accepts is one the merge reads without an error.
struct RecordCheck {
    bool valid = false;
    std::string reason;
};
RecordCheck check_record(const std::filesystem::path& path, const std::string& study_hash,
                         const std::string& case_name, const std::string& variant,
                         std::int64_t realisation);
// The stamp of a record check_record accepted; throws FileError otherwise.
RecordStamp read_record_stamp(const std::filesystem::path& path);

// What the rounds of a precision study read of a record: its stamp and its /summary attributes
// (floating-point and integer ones as numbers; strings as texts; a realisation that did not run
// has none). Reads no dataset (check_record does): for a record check_record accepted, or one
// just written. Throws FileError when it is not a record.
struct RecordSummary {
    RecordStamp stamp;
    std::map<std::string, double> numbers;
    std::map<std::string, std::string> texts;
};
RecordSummary read_record_summary(const std::filesystem::path& path);

// A cell a precision target sized: why it stopped, its rounds, and per quantity what
// studies/precision.hpp found (layout.hpp's precision_* attributes).
struct CellPrecision {
    std::string stopped; // "targets_reached", "max_realisations", "none_ran" or "running"
    std::int64_t rounds = 0;
    std::vector<std::string> quantities;
    std::vector<std::int64_t> n, reached; // reached: 1 or 0
    std::vector<double> estimate, half_width, target;
};

// One cell of a study (case × variant) as the merge sees it: its resolved config, and per
// realisation the record's path (relative to the study folder) and the seeds it was given; a
// precision study's outcome for the cell; a cross-check companion's parent variant and name.
struct StudyCell {
    std::string case_name, variant, config_toml;
    std::vector<std::string> records;
    std::vector<std::int64_t> packing_seeds, fibre_seeds;
    std::optional<CellPrecision> precision;
    std::string cross_check_of, cross_check_name;
};

// Merges the records under `study_dir` into study_dir/study.h5 (atomically): per cell the table
// of realisations (a row each, status "missing" where no valid record is, its message saying
// why), the curves, event logs, main crack paths and failed disks as ragged arrays; `provenance`
// as attributes of /provenance. A record is read whole and checked (check_record) before any of
// it is merged: a damaged one is left out, reported in the outcome, and left as it is (the merge
// changes no record). Throws only when study.h5 cannot be written.
struct DamagedRecord {
    std::filesystem::path path;
    std::string reason; // check_record's
};
struct MergeOutcome {
    std::int64_t merged = 0;            // valid records merged
    std::vector<DamagedRecord> damaged; // present but not valid, in study order
};
MergeOutcome write_study_file(const std::filesystem::path& study_dir,
                              const std::vector<StudyCell>& cells, const std::string& study_hash,
                              const std::vector<std::pair<std::string, std::string>>& provenance);

} // namespace cdem::io
