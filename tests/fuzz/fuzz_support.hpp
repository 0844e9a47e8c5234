// Shared by the fuzz targets: what counts as a finding. A config input may only end in resolved
// settings or in one of the documented errors (ConfigError, StudyError); anything else — another
// exception, a failed round trip — aborts, so that libFuzzer records the input as a crash.
#pragma once

#include "config/keys.hpp"
#include "config/load.hpp"

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace cdem::fuzz {

[[noreturn]] inline void finding(const std::string& what) {
    std::fprintf(stderr, "fuzz finding: %s\n", what.c_str());
    std::abort();
}

// The shipped configs name their material files relative to configs/cases, the study files
// their cases relative to configs/studies: fuzzed inputs mutated from them resolve the same way.
inline std::filesystem::path shipped(const char* folder) {
    return std::filesystem::path(CDEM_SOURCE_DIR) / "configs" / folder;
}

// The resolved TOML of valid settings must load again (material file paths are resolved, so
// from the working directory) and give the same TOML: what outputs record reads back.
inline void check_round_trip(const RunSettings& settings) {
    const std::string first = config::to_toml(settings, false);
    std::string second;
    try {
        second = config::to_toml(config::load_text(first, "resolved.toml"), false);
    } catch (const config::ConfigError& e) {
        finding(std::string("the resolved TOML does not load again: ") + e.what() + "\n" + first);
    }
    if (second != first)
        finding("the resolved TOML reads back differently:\n" + first + "\n---\n" + second);
}

// Runs `body`; a ConfigError is an accepted outcome, any other exception a finding.
template <class Body>
void expect_config_outcome(const char* what, Body&& body) {
    try {
        body();
    } catch (const config::ConfigError&) {
    } catch (const std::exception& e) {
        finding(std::string(what) + ": unexpected exception: " + e.what());
    } catch (...) {
        finding(std::string(what) + ": unexpected non-standard exception");
    }
}

} // namespace cdem::fuzz
