// Helpers shared by the test files: a fresh folder per test, a readable "contains" check, and the
// verdicts of `cdem validate`'s cases.
#pragma once

#include "config/keys.hpp"
#include "core/specimen.hpp"
#include "core/verification.hpp"
#include "test_seed.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace cdem::test {

// temp/<prefix>_<test name>, created empty when the test starts and removed when it ends.
class TemporaryFolder {
  public:
    explicit TemporaryFolder(const std::string& prefix)
        : path_(std::filesystem::temp_directory_path() /
                (prefix + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
        std::filesystem::remove_all(path_);
        std::filesystem::create_directories(path_);
    }
    ~TemporaryFolder() {
        std::error_code ignored;
        std::filesystem::remove_all(path_, ignored);
    }
    TemporaryFolder(const TemporaryFolder&) = delete;
    TemporaryFolder& operator=(const TemporaryFolder&) = delete;
    [[nodiscard]] const std::filesystem::path& path() const { return path_; }

  private:
    std::filesystem::path path_;
};

// Each result of a verification case printed with what it needed, and expected to pass.
inline void expect_every_check_passes(const std::vector<cdem::VerificationResult>& results) {
    for (const auto& r : results) {
        std::cout << r.name << ": " << r.quantity << " " << r.measured << " (needed " << r.reference
                  << ")\n";
        EXPECT_TRUE(r.pass) << r.name;
    }
}

// A small seeded packing at the defaults (fast growth), its disks nudged off their rest state
// so that every beam carries load: the fixture of the stress-sum tests.
inline cdem::Specimen loaded_packing(std::int64_t disks, std::uint64_t seed) {
    auto s = cdem::config::defaults();
    s.specimen.kind = "packing";
    s.packing.disks = disks;
    s.packing.growth_rate = 0.05;
    cdem::Specimen sp = cdem::build_specimen(s);
    Random rng(test_seed(seed));
    for (std::size_t k = 0; k < sp.particles.size(); ++k) {
        sp.particles.x[k] += rng.uniform(-1e-7, 1e-7);
        sp.particles.y[k] += rng.uniform(-1e-7, 1e-7);
        sp.particles.phi[k] += rng.uniform(-1e-4, 1e-4);
    }
    return sp;
}

} // namespace cdem::test

// Checks that a message contains a phrase, printing both when it does not.
#define EXPECT_CONTAINS(haystack, needle)                                                          \
    EXPECT_NE(std::string(haystack).find(needle), std::string::npos)                               \
        << "text: " << (haystack) << "\nexpected to contain: " << (needle)
