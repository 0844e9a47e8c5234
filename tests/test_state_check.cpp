// The state-checking mode (core/state_check.hpp): a run with the checks on gives the same run
// as without them and its states pass; each kind of corruption of a state is caught and named.
#include "config/load.hpp"
#include "core/fracture.hpp"
#include "core/state_check.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace {

cdem::RunSettings small_single_fibre() {
    auto s =
        cdem::config::load_file(std::string(CDEM_SOURCE_DIR) + "/configs/cases/single_fibre.toml");
    s.packing.disks = 250;
    s.fibres.radius = 5.5;
    s.interface.strength = 150e6; // debonding as well as matrix failure: broken bonds of both
    return s;
}

// One failure run with the checks on, shared by the tests (a few seconds under the sanitizers).
const cdem::FractureResult& checked_run() {
    static const cdem::FractureResult r = [] {
        cdem::RunSettings s = small_single_fibre();
        s.solver.check_state = true;
        return cdem::run_to_failure(s, cdem::build_specimen(s));
    }();
    return r;
}

bool mentions(const std::vector<std::string>& found, const std::string& what) {
    for (const auto& f : found)
        if (f.find(what) != std::string::npos)
            return true;
    return false;
}

} // namespace

// Checking reads the state and changes nothing: the same events, curve and final state.
TEST(StateCheck, ChecksChangeNoResult) {
    const cdem::FractureResult& checked = checked_run();
    cdem::RunSettings s = small_single_fibre();
    s.solver.check_state = false;
    const cdem::FractureResult plain = cdem::run_to_failure(s, cdem::build_specimen(s));
    ASSERT_EQ(checked.events.size(), plain.events.size());
    EXPECT_EQ(checked.report.steps, plain.report.steps);
    EXPECT_EQ(checked.report.peak_load, plain.report.peak_load);
    EXPECT_EQ(checked.final_state.particles.x, plain.final_state.particles.x);
    EXPECT_EQ(checked.report.status, "failed");
    // and the final state, with broken matrix and interface bonds, passes
    EXPECT_GT(checked.report.broken_matrix_bonds, 0);
    EXPECT_GT(checked.report.broken_interface_bonds, 0);
    const auto found = cdem::check_state(checked.final_state, checked.failed);
    EXPECT_TRUE(found.empty()) << found.front();
}

// Each kind of corruption of a consistent state is caught and named (one test, so the failure
// run behind it runs once: a few seconds under the sanitizers).
TEST(StateCheck, CatchesEachKindOfCorruption) {
    const cdem::FractureResult& r = checked_run();
    {
        cdem::Model m = r.final_state;
        m.particles.x[5] = std::numeric_limits<double>::quiet_NaN();
        m.particles.mass[7] = -1.0;
        const auto found = cdem::check_state(m);
        EXPECT_TRUE(mentions(found, "disk 5: x = nan")) << found.front();
        EXPECT_TRUE(mentions(found, "disk 7: radius"));
    }
    {
        cdem::Model m = r.final_state;
        const auto n = static_cast<std::int32_t>(m.particles.size());
        m.bonds.j[3] = n + 4;
        m.bonds.damage[4] = 2.0;
        m.bonds.length0[6] = 0.0;
        // the stiffnesses the loop reads no longer those of E, S, I, L0: one ulp, or E changed
        // without them
        m.bonds.bending_stiffness[8] = std::nextafter(m.bonds.bending_stiffness[8], 0.0);
        m.bonds.beam.modulus[9] *= 2.0;
        const auto found = cdem::check_state(m);
        EXPECT_TRUE(mentions(found, "bond 3: endpoints")) << found.front();
        EXPECT_TRUE(mentions(found, "bond 4: damage 2"));
        EXPECT_TRUE(mentions(found, "bond 6: L0 0"));
        EXPECT_TRUE(mentions(found, "bond 8: stiffnesses"));
        EXPECT_TRUE(mentions(found, "bond 9: stiffnesses"));
    }
    {
        cdem::Model m = r.final_state;
        m.particles.vx.pop_back();
        EXPECT_TRUE(mentions(cdem::check_state(m), "particle array vx"));
    }
    {
        // RDEF breaks every bond of a failed disk (MODEL.md §7): an intact one is a violation
        cdem::Model m = r.final_state;
        std::size_t k = 0;
        while (k < m.bonds.size() && !r.failed[static_cast<std::size_t>(m.bonds.i[k])])
            ++k;
        ASSERT_LT(k, m.bonds.size());
        m.bonds.state[k] = cdem::BondState::intact;
        const auto found = cdem::check_state(m, r.failed);
        EXPECT_TRUE(mentions(found, "bond " + std::to_string(k) + " between disks"))
            << found.front();
    }
    {
        cdem::Model m = r.final_state;
        m.particles.vy[2] = std::numeric_limits<double>::infinity();
        try {
            cdem::require_consistent_state(m);
            FAIL() << "no StateError";
        } catch (const cdem::StateError& e) {
            const std::string what = e.what();
            EXPECT_NE(what.find("state check failed at step " + std::to_string(m.step)),
                      std::string::npos)
                << what;
            EXPECT_NE(what.find("disk 2: vy = inf"), std::string::npos) << what;
        }
    }
}
