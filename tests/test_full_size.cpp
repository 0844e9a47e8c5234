// The checks at their full size, where a reduced size cannot stand in for them. Labelled
// "full_size": the release preset runs them, the sanitizer preset does not (tests/CMakeLists.txt).
#include "config/keys.hpp"
#include "config/load.hpp"
#include "core/verification.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <iostream>
#include <string>

namespace {

std::vector<cdem::VerificationResult> run_full(const std::string& name) {
    cdem::VerificationOptions options;
    options.full = true;
    options.cases.emplace("plate_with_hole",
                          cdem::config::load_file(std::string(CDEM_SOURCE_DIR) +
                                                  "/configs/cases/plate_with_hole.toml"));
    for (const auto& c : cdem::verification_cases(cdem::config::defaults(), options))
        if (c.name == name)
            return c.run();
    ADD_FAILURE() << "no verification case " << name;
    return {};
}

} // namespace

// `cdem validate plate_hole_crack --full` (MODEL.md §8): 10 plates of 10⁴ disks (hole radius 10
// mean diameters) loaded to failure; the main crack starts at the hole edge within 20° of ±90°
// from the load and runs across it in at least 9 of them. The start holds on these seeds, 1-10;
// over seeds 1-20 it holds in 13, and at 2500 disks (hole radius 5 diameters) in 8 (README,
// Verification): the particle σ_h's spread (CoV 0.4) competes with a concentration zone a few
// disks across.
TEST(FullSize, PlateWithAHoleCracksFromTheHoleAcrossTheLoad) {
    const auto results = run_full("plate_hole_crack");
    ASSERT_EQ(results.size(), 2u);
    cdem::test::expect_every_check_passes(results);
}
