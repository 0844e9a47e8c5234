// Reading a study's merged file (STUDY_DIR/study.h5, written by io/study_file.cpp) for the
// statistics (`cdem stats`, `cdem report`), and writing their results back into it as /stats.
// Names are io/layout.hpp's; this module and study_file.cpp are the only ones that know them.
//
// The reader checks what it reads: a file that is not HDF5, not a study file, of another schema
// version, or with a table whose columns disagree in length is refused with a FileError naming
// the file and what is wrong.
#pragma once

#include "study_file.hpp" // CellPrecision

#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace cdem::io {

// Ragged arrays of a cell: row r of the realisations table owns entries [offsets[r],
// offsets[r + 1]) of every column (layout.hpp, "the ragged arrays").
struct RaggedColumns {
    std::vector<std::int64_t> offsets;                  // realisations + 1
    std::map<std::string, std::vector<double>> columns; // [entry] (points: interleaved x, y)
};

// One cell (case × variant) of a study file.
struct StudyCellData {
    std::string case_name, variant, config_toml;
    std::size_t realisations = 0;
    std::vector<std::string> column_order;                 // the table's columns, in file order
    std::map<std::string, std::vector<double>> numbers;    // numeric columns (integers as doubles,
                                                           // −1 where a realisation has none)
    std::map<std::string, std::vector<std::string>> texts; // string columns
    RaggedColumns curves;                     // displacement, load, ... per realisation
    RaggedColumns main_crack;                 // "xy": the main crack's polyline
    RaggedColumns failed;                     // "xy": final positions of the failed disks
    double box_width = 0.0, box_height = 0.0; // the specimen [0, w] × [0, h]; 0 if unknown
    // A cross-check's companion cell (layout.hpp): the variant of its parent cell, whose
    // realisation r it ran again on the same seeds, and the cross-check's name; empty otherwise.
    std::string cross_check_of, cross_check_name;
    // A cell a precision target sized: why it stopped, and each quantity's interval.
    std::optional<CellPrecision> precision;
};

struct StudyData {
    std::filesystem::path file;
    std::vector<std::pair<std::string, std::string>> provenance; // /provenance attributes
    std::vector<StudyCellData> cells;                            // in file (name) order

    // A provenance attribute, or "" when absent.
    [[nodiscard]] std::string provenance_value(const std::string& key) const;
};

// Reads STUDY_DIR/study.h5 (or the file itself if `path` is a file). Throws FileError.
StudyData read_study_data(const std::filesystem::path& path);

// The study file of a study folder, or the file given. Throws FileError (naming the folder and
// saying how to make one) when there is none.
std::filesystem::path study_file_of(const std::filesystem::path& path);

// The arrays of a study's statistics, per cell (studies/analysis.hpp computes them).
struct CellStatsArrays {
    std::string case_name, variant;
    // damage-probability map [row, column] (row-major), its grid, realisations averaged
    std::vector<double> damage_probability;
    std::size_t map_rows = 0, map_columns = 0;
    double map_x0 = 0.0, map_y0 = 0.0, map_cell = 0.0;
    std::int64_t map_realisations = 0;
    // load–displacement envelope: grid, median, low and high quantile, curves contributing
    std::vector<double> envelope_displacement, envelope_median, envelope_low, envelope_high;
    std::vector<std::int64_t> envelope_count;
    double envelope_low_quantile = 0.05, envelope_high_quantile = 0.95;
    // running mean and its interval per quantity, against the number of realisations
    struct Convergence {
        std::string quantity;
        std::vector<std::int64_t> n;
        std::vector<double> mean, low, high;
    };
    std::vector<Convergence> convergence;
};

// Replaces the /stats group of the study file (layout.hpp) with these arrays and the JSON text
// of the statistics (attribute `json`), atomically: a new file with everything else copied is
// fsynced and renamed over the old one, so a kill leaves the old file or the new one.
void write_study_stats(const std::filesystem::path& study_file, const std::string& json,
                       const std::vector<CellStatsArrays>& cells);

} // namespace cdem::io
