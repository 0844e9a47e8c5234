// The analytic verification cases of `cdem validate` (core/verification.cpp), run as tests: the
// command and the suite call the same code, so what users see verified is what CI checks.
#include "core/verification.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace {

const cdem::VerificationCase& find_case(const std::string& name) {
    const auto& cases = cdem::verification_cases();
    const auto it =
        std::find_if(cases.begin(), cases.end(), [&](auto& c) { return c.name == name; });
    if (it == cases.end())
        throw std::runtime_error("no verification case " + name);
    return *it;
}

TEST(Verification, CantileverTipDeflectionMatchesEulerBernoulli) {
    const auto r = find_case("cantilever").run();
    std::cout << "tip deflection " << r.measured << " vs F L^3/(3EI) = " << r.reference << "\n";
    EXPECT_TRUE(r.pass);
    EXPECT_LE(std::abs(r.measured - r.reference) / r.reference, 5e-3);
    EXPECT_GT(r.measured, 0.0); // deflects along the force
}

TEST(Verification, TwoDiskEnergyDoesNotDrift) {
    const auto r = find_case("two_disk_energy").run();
    std::cout << "relative energy drift over 1e4 steps " << r.measured << "\n";
    EXPECT_TRUE(r.pass);
    EXPECT_LT(r.measured, 1e-6);
}

TEST(Verification, EveryCaseHasAUniqueNameAndAFiniteResult) {
    const auto& cases = cdem::verification_cases();
    for (std::size_t a = 0; a < cases.size(); ++a)
        for (std::size_t b = a + 1; b < cases.size(); ++b)
            EXPECT_NE(cases[a].name, cases[b].name);
    for (const auto& c : cases) {
        const auto r = c.run();
        EXPECT_EQ(r.name, c.name);
        EXPECT_TRUE(std::isfinite(r.measured)) << c.name;
        EXPECT_GT(r.tolerance, 0.0) << c.name;
    }
}

} // namespace
