// Fuzz target: the bytes as TOML text, read three ways — a run config (config::load_text), a
// study file (study::load_study_text) and a study folder's definition (study::read_definition).
// Each must end in valid settings or a ConfigError / StudyError; valid results must survive their
// round trip through the text outputs record.
#include "fuzz_support.hpp"

#include "studies/study.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

namespace {

using cdem::fuzz::finding;

void fuzz_run_config(const std::string& text) {
    cdem::fuzz::expect_config_outcome("load_text", [&] {
        const cdem::RunSettings s =
            cdem::config::load_text(text, "fuzz.toml", {}, cdem::fuzz::shipped("cases"));
        cdem::fuzz::check_round_trip(s);
    });
}

// A study's cells hold resolved configs; its definition text (study.toml of the folder) must read
// back to the same cells, and every cell's config must load.
void check_study_round_trip(const cdem::study::ResolvedStudy& study) {
    cdem::study::ResolvedStudy back;
    try {
        back = cdem::study::read_definition(study.text, "study.toml");
    } catch (const cdem::study::StudyError& e) {
        finding(std::string("a study's definition does not read back: ") + e.what() + "\n" +
                study.text);
    }
    if (back.hash != study.hash || back.cells.size() != study.cells.size())
        finding("a study's definition reads back to other cells:\n" + study.text);
    for (std::size_t i = 0; i < study.cells.size(); ++i) {
        const auto &a = study.cells[i], &b = back.cells[i];
        if (a.case_name != b.case_name || a.variant != b.variant ||
            a.config_toml != b.config_toml || a.cross_check_of != b.cross_check_of)
            finding("cell " + a.case_name + "/" + a.variant + " reads back differently");
        try {
            cdem::config::load_text(a.config_toml, "cell.toml");
        } catch (const cdem::config::ConfigError& e) {
            finding("a cell's resolved config does not load: " + std::string(e.what()));
        }
    }
}

void fuzz_study_file(const std::string& text) {
    try {
        check_study_round_trip(
            cdem::study::load_study_text(text, "fuzz_study.toml", cdem::fuzz::shipped("studies")));
    } catch (const cdem::study::StudyError&) {
    } catch (const std::exception& e) {
        finding(std::string("load_study_text: unexpected exception: ") + e.what());
    }
}

void fuzz_study_definition(const std::string& text) {
    cdem::study::ResolvedStudy study;
    try {
        study = cdem::study::read_definition(text, "study.toml");
    } catch (const cdem::study::StudyError&) {
        return;
    } catch (const std::exception& e) {
        finding(std::string("read_definition: unexpected exception: ") + e.what());
    }
    // A definition's cells are only read when a realisation runs; a broken cell config is then a
    // ConfigError. A few cells are enough to cover the path.
    for (std::size_t i = 0; i < study.cells.size() && i < 4; ++i) {
        const auto& cell = study.cells[i];
        cdem::fuzz::expect_config_outcome("realisation_settings", [&] {
            const auto seeds = cdem::study::realisation_seeds(study.definition, cell, 0);
            cdem::fuzz::check_round_trip(cdem::study::realisation_settings(cell, seeds));
        });
    }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    fuzz_run_config(text);
    fuzz_study_file(text);
    fuzz_study_definition(text);
    return 0;
}
