// Determinism (ARCHITECTURE.md): the same settings give the same bytes. A hash of the whole
// dynamic state after a fixed number of steps is compared with a committed constant, so any
// change of arithmetic, evaluation order or compiler flags that alters results shows up here.
// A deliberate change regenerates the constant: CDEM_REGENERATE=1 tests/test_determinism.
#include "config/keys.hpp"
#include "core/state_hash.hpp"
#include "core/step.hpp"
#include "core/uniaxial_tension.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

namespace {

const std::string data_file = std::string(CDEM_SOURCE_DIR) + "/tests/data/state_hashes.txt";

// `name = 0x...` lines; `#` starts a comment.
std::map<std::string, std::string> read_hashes() {
    std::map<std::string, std::string> out;
    std::ifstream in(data_file);
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#')
            continue;
        std::istringstream s(line);
        std::string name, eq, value;
        if (s >> name >> eq >> value && eq == "=")
            out[name] = value;
    }
    return out;
}

void write_hashes(const std::map<std::string, std::string>& hashes) {
    std::ofstream out(data_file);
    out << "# 64-bit FNV-1a hashes of the dynamic state (core/state_hash.hpp) after a fixed run.\n"
        << "# Exact: no tolerance. Regenerate after a deliberate change of results with\n"
        << "#   CDEM_REGENERATE=1 build/release/tests/test_determinism\n";
    for (const auto& [name, value] : hashes)
        out << name << " = " << value << "\n";
}

std::string hex(std::uint64_t h) {
    std::ostringstream s;
    s << "0x" << std::hex << h;
    return s.str();
}

std::uint64_t hash_after_steps(int steps) {
    cdem::Model m = cdem::build_tension_model(cdem::config::defaults());
    cdem::compute_initial_forces(m);
    for (int k = 0; k < steps; ++k)
        cdem::step(m);
    return cdem::state_hash(m);
}

TEST(Determinism, StateHashAfter3000StepsOfTheDefaultTensionMatchesTheCommittedValue) {
    const std::string name = "default_tension_3000_steps";
    const std::string measured = hex(hash_after_steps(3000));
    auto hashes = read_hashes();
    if (std::getenv("CDEM_REGENERATE")) {
        hashes[name] = measured;
        write_hashes(hashes);
        GTEST_SKIP() << "regenerated " << name << " = " << measured << " in " << data_file;
    }
    ASSERT_TRUE(hashes.count(name)) << "no " << name << " in " << data_file;
    EXPECT_EQ(measured, hashes[name]);
}

TEST(Determinism, TwoRunsOfTheSameSettingsGiveTheSameState) {
    EXPECT_EQ(hash_after_steps(500), hash_after_steps(500));
}

TEST(Determinism, TheHashSeesAOneUlpChange) {
    cdem::Model m = cdem::build_tension_model(cdem::config::defaults());
    const auto before = cdem::state_hash(m);
    m.particles.x[7] = std::nextafter(m.particles.x[7], 1.0);
    EXPECT_NE(before, cdem::state_hash(m));
}

} // namespace
