// A study: cases × variants × realisations, each realisation a pure function of (the cell's
// resolved config, realisation id). This file reads a study TOML, resolves it into cells whose
// configs hold every key (materials inlined), and derives each realisation's seeds from named
// streams — never drawn — so that any realisation can be re-run alone (`cdem run --from-study`).
#pragma once

#include "core/settings.hpp"

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace cdem::study {

// Bad study input: the message names the file, the key (and line), the value and what is
// accepted.
class StudyError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

struct CaseEntry {
    std::string name;                   // the cell's name, [a-z0-9_] (also a folder name)
    std::string config;                 // the case config (a path relative to the study file)
    std::vector<std::string> overrides; // `set`: key=value, as `cdem run --set`
};

struct VariantEntry {
    std::string name;
    std::vector<std::string> overrides; // applied after the case's
};

// [study] of a study file.
struct StudyDefinition {
    std::string name;
    std::int64_t seed = 1;
    std::int64_t realisations = 1; // per cell
    // which sources of variability change per realisation: "packing", "fibre_layout", "both",
    // or "nested" (layouts fibre layouts × realisations / layouts packings each)
    std::string vary = "both";
    std::int64_t layouts = 1;
    // variants of a case share the seeds of each realisation (common random numbers: a
    // comparison of variants is paired); false gives each variant its own
    bool paired_variants = true;
    double time_limit = 0.0; // [s] per realisation, 0: none (a limited one is recorded so)
    std::vector<CaseEntry> cases;
    std::vector<VariantEntry> variants; // none given: one, "default"
};

// One cell: a case under one variant, with its resolved config.
struct Cell {
    std::string case_name, variant;
    std::string config_toml; // every key (config::to_toml), materials inlined, seeds as given
};

struct ResolvedStudy {
    StudyDefinition definition;
    std::vector<Cell> cells; // cases in file order, variants within each case
    std::string text;        // the self-contained definition STUDY_DIR/study.toml holds
    std::string hash;        // of that text: 16 hex digits
    std::string source;      // the study file it came from
    // Whole-state checks in every realisation (`--check-state`, core/state_check.hpp), besides
    // the build's default; not part of the definition: checking changes no result.
    bool check_state = false;
};

// Reads a study file and resolves every cell (loading each case config with its overrides).
ResolvedStudy load_study(const std::filesystem::path& file);
// The same from text; `source` names it in messages, case configs are taken relative to `base`.
ResolvedStudy load_study_text(const std::string& text, const std::string& source,
                              const std::filesystem::path& base);
// Reads the self-contained definition a study folder holds (what load_study wrote as `text`).
ResolvedStudy read_definition(const std::string& text, const std::string& source);

// The seeds of realisation r of a cell (MODEL.md's named streams, core/seeds.hpp):
//   cell     = derive(study seed, "study.cell", fnv1a(case [+ "/" + variant unless paired]))
//   packing  = derive(cell, "study.packing", packing index)
//   fibres   = derive(cell, "study.fibre_layout", layout index)
// with the indices of `vary`: "packing" (r, 0), "fibre_layout" (0, r), "both" (r, r),
// "nested" (r, r / (realisations / layouts)). Values fit the keys' range [0, 9e18].
struct RealisationSeeds {
    std::int64_t packing = 0, fibre_layout = 0;
};
RealisationSeeds realisation_seeds(const StudyDefinition& d, const std::string& case_name,
                                   const std::string& variant, std::int64_t realisation);

// The settings of realisation r: the cell's config with the realisation's seeds.
RunSettings realisation_settings(const Cell& cell, const RealisationSeeds& seeds);

// The record of realisation r of a cell, relative to the study folder:
// records/<case>/<variant>/r<realisation, 6 digits>.h5.
std::string record_path(const Cell& cell, std::int64_t realisation);

} // namespace cdem::study
