// Impossible requests refused before any work (core/feasibility.hpp): each check on a request just
// inside and just outside what can be met, the message naming the keys; every shipped config
// passes; the expected box is the packer's box; the refusal reaches the config loader.
#include "config/load.hpp"
#include "core/feasibility.hpp"
#include "core/geometry.hpp"
#include "core/packing.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace {

cdem::RunSettings packing_settings() {
    auto s = cdem::config::load_text("[specimen]\nkind = \"packing\"\n[packing]\ndisks = 2000\n",
                                     "test");
    return s;
}

std::string joined(const std::vector<std::string>& findings) {
    std::string all;
    for (const auto& f : findings)
        all += f + "\n";
    return all;
}

void expect_refused(const cdem::RunSettings& s, const std::string& key, const std::string& why) {
    const auto found = cdem::infeasible_requests(s);
    ASSERT_FALSE(found.empty()) << "expected a refusal naming " << key;
    EXPECT_NE(joined(found).find(key), std::string::npos) << joined(found);
    EXPECT_NE(joined(found).find(why), std::string::npos) << joined(found);
}

void expect_feasible(const cdem::RunSettings& s) {
    const auto found = cdem::infeasible_requests(s);
    EXPECT_TRUE(found.empty()) << joined(found);
}

} // namespace

TEST(Feasibility, CompacityAboveRandomJammingIsRefusedUnlessTheDisksCanCrystallise) {
    auto s = packing_settings();
    s.packing.target_compacity = cdem::random_jamming_bound;
    expect_feasible(s);
    s.packing.target_compacity = 0.89;
    expect_refused(s, "packing.target_compacity = 0.89", "jam below 0.88");
    s.packing.radius_cov = 0.0; // equal disks can order towards the hexagonal 0.9069
    expect_feasible(s);
}

TEST(Feasibility, RadiiThatTheTruncationLetsGoNegativeAreRefused) {
    auto s = packing_settings();
    s.packing.radius_cov = 0.3;
    s.packing.truncation = 3.0; // 1 − 3 · 0.3 > 0
    expect_feasible(s);
    s.packing.truncation = 3.5; // 1 − 3.5 · 0.3 < 0
    expect_refused(s, "packing.radius_cov = 0.3", "allows radii <= 0");
}

TEST(Feasibility, AHoleMustBeLargerThanADiskAndLeaveALigamentToEveryEdge) {
    auto s = packing_settings(); // about 44 x 44 mean diameters
    const double width_diameters =
        cdem::expected_box(s).width() / (2.0 * cdem::expected_mean_radius(s));
    s.hole.radius_ratio = 0.1;
    expect_feasible(s);
    s.hole.radius_ratio = 0.5 / width_diameters; // half a disk diameter
    expect_refused(s, "hole.radius_ratio", "smaller than one disk");
    s.hole.radius_ratio = 0.47; // 1.3 diameters of material left on each side of 44
    expect_refused(s, "hole.radius_ratio = 0.47", "too small for the hole");
    s.hole.radius_ratio = 0.1;
    s.hole.x = 0.05; // the hole cuts the left edge
    expect_refused(s, "hole.x = 0.05", "too small for the hole");
}

TEST(Feasibility, FibresTheSpecimenCannotHoldAreRefusedWithTheLayoutsReason) {
    auto s = packing_settings(); // about 89 x 89 mean radii
    s.fibres.arrangement = "single";
    s.fibres.radius = 35.0; // 2 (35 + 0.2 · 35) = 84 of 89 mean radii
    expect_feasible(s);
    s.fibres.radius = 60.0;
    expect_refused(s, "fibres.radius = 60", "one fibre does not fit the box");

    s.fibres.arrangement = "random";
    s.fibres.radius = 5.0;
    s.fibres.min_gap = 0.0;
    s.fibres.volume_fraction = 0.45;
    expect_feasible(s);
    s.fibres.volume_fraction = 0.6; // above RSA saturation (0.547), below hexagonal packing
    expect_refused(s, "fibres.arrangement = \"random\"", "saturates at 0.547");
    s.fibres.volume_fraction = 0.89; // above even the hexagonal close packing (0.9069 − edges)
    expect_refused(s, "fibres.arrangement = \"random\"", "hexagonal close packing");

    s.fibres.arrangement = "square";
    s.fibres.min_gap = 0.2;
    s.fibres.volume_fraction = 0.6;
    expect_feasible(s);
    s.fibres.volume_fraction = 0.7; // π/4 / 1.1² = 0.649 at most with this gap
    expect_refused(s, "fibres.arrangement = \"square\"", "holds at most V_f");

    for (const char* preset : {"dense", "dilute"}) {
        s.fibres.arrangement = preset;
        s.fibres.radius = 6.0;
        expect_feasible(s);
    }
}

TEST(Feasibility, TheExpectedBoxIsThePackersBoxToAFewPercent) {
    cdem::PackingSettings p = packing_settings().packing;
    p.disks = 400;
    for (const bool correct : {false, true}) {
        p.correct_cov = correct;
        cdem::RunSettings s = packing_settings();
        s.packing = p;
        const cdem::Box expected = cdem::expected_box(s);
        const cdem::Packing packing = cdem::generate_packing(p, 1.0, 1.0);
        // The drawn radii's mean square differs from its expectation by O(1/√N).
        EXPECT_NEAR(expected.width() / packing.width, 1.0, 0.02);
        EXPECT_NEAR(expected.height() / packing.height, 1.0, 0.02);
    }
}

TEST(Feasibility, LatticeCountsAndBoxAreTheBuiltOnes) {
    cdem::RunSettings s = cdem::config::load_text("", "test"); // a 40 x 23 lattice
    EXPECT_EQ(cdem::expected_disks(s), 40 * 23 - 11);
    EXPECT_DOUBLE_EQ(cdem::expected_box(s).width(), 2.0 * 40 * s.specimen.disk_radius);
}

TEST(Feasibility, MemoryEstimateGrowsWithTheDisksAndTheMachineHasSome) {
    auto s = packing_settings();
    const double small = cdem::memory_estimate_bytes(s);
    s.packing.disks = 10'000'000;
    EXPECT_DOUBLE_EQ(cdem::memory_estimate_bytes(s) - small,
                     cdem::memory_bytes_per_disk * (10'000'000 - 2000));
    EXPECT_GT(cdem::machine_memory_bytes(), 0.0);
}

TEST(Feasibility, TheLoaderRefusesAnImpossibleRequestNamingTheSource) {
    try {
        (void)cdem::config::load_text("[specimen]\nkind = \"packing\"\n[packing]\ndisks = 2000\n"
                                      "target_compacity = 0.9\n",
                                      "impossible.toml");
        FAIL() << "an unreachable compacity was accepted";
    } catch (const cdem::config::ConfigError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("impossible.toml: impossible request: packing.target_compacity"),
                  std::string::npos)
            << what;
    }
}

TEST(Feasibility, EveryShippedConfigIsFeasible) {
    const std::filesystem::path root = std::filesystem::path(CDEM_SOURCE_DIR) / "configs";
    int loaded = 0;
    for (const char* folder : {"cases", "demo", "calibration", "packing"}) {
        if (!std::filesystem::is_directory(root / folder))
            continue;
        for (const auto& entry : std::filesystem::directory_iterator(root / folder)) {
            if (entry.path().extension() != ".toml")
                continue;
            SCOPED_TRACE(entry.path().string());
            EXPECT_NO_THROW((void)cdem::config::load_file(entry.path()));
            ++loaded;
        }
    }
    EXPECT_GT(loaded, 5);
}
