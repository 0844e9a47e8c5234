// The specimens a study shares between the variants on one packing (studies/specimen_cache.hpp):
// the sections its key leaves out change no specimen (so two settings with one key build the
// same bytes), the sections it keeps do change the key, and the cache hands out exactly what
// build_specimen builds, to concurrent callers too.
#include "studies/specimen_cache.hpp"

#include "config/load.hpp"

#include <gtest/gtest.h>

#include <string>
#include <thread>
#include <vector>

using namespace cdem;

namespace {

// A small dense fibre array, fast to pack.
RunSettings small_array(const std::vector<std::string>& overrides = {}) {
    std::vector<std::string> all{"packing.disks=400", "fibres.radius=4.0"};
    all.insert(all.end(), overrides.begin(), overrides.end());
    return config::load_file(CDEM_SOURCE_DIR "/configs/cases/dense_array.toml", all);
}

void expect_same_specimen(const Specimen& a, const Specimen& b) {
    EXPECT_EQ(a.particles.x, b.particles.x);
    EXPECT_EQ(a.particles.y, b.particles.y);
    EXPECT_EQ(a.particles.radius, b.particles.radius);
    EXPECT_EQ(a.particles.mass, b.particles.mass);
    EXPECT_EQ(a.particles.phase, b.particles.phase);
    EXPECT_EQ(a.bonds.i, b.bonds.i);
    EXPECT_EQ(a.bonds.j, b.bonds.j);
    EXPECT_EQ(a.bonds.family, b.bonds.family);
    EXPECT_EQ(a.bonds.length0, b.bonds.length0);
    EXPECT_EQ(a.bonds.axial_stiffness, b.bonds.axial_stiffness);
    EXPECT_EQ(a.bonds.bending_stiffness, b.bonds.bending_stiffness);
    EXPECT_EQ(a.bonds.beam.modulus, b.bonds.beam.modulus);
    ASSERT_EQ(a.fibres.fibres.size(), b.fibres.fibres.size());
    for (std::size_t k = 0; k < a.fibres.fibres.size(); ++k) {
        EXPECT_EQ(a.fibres.fibres[k].x, b.fibres.fibres[k].x);
        EXPECT_EQ(a.fibres.fibres[k].radius, b.fibres.fibres[k].radius);
    }
}

// What a weak and a strong interface, a quasi-static and an explicit run, and every other
// section the key leaves out can differ in.
const std::vector<std::string> outside_the_key{
    "interface.strength=150e6",    "interface.fracture_energy=12", "interface.softening=bilinear",
    "interface.mode_mixity=0.5",   "loading.solver=dynamic",       "loading.duration=80",
    "loading.strain=2e-3",         "failure.check_every=5",        "failure.stop_load_drop=0.5",
    "failure.debond_arc=45",       "contact.friction=0.3",         "stress.grid_cell=3",
    "solver.time_step_safety=0.2", "boundary.depth=2.5",
};

} // namespace

TEST(SpecimenCache, TheSectionsLeftOutOfTheKeyChangeNoSpecimen) {
    const RunSettings base = small_array({"loading.solver=quasi-static"});
    const RunSettings other = small_array(outside_the_key);
    EXPECT_EQ(study::specimen_key(base), study::specimen_key(other));
    expect_same_specimen(build_specimen(base), build_specimen(other));
}

TEST(SpecimenCache, TheSectionsItKeepsChangeTheKey) {
    const std::string base = study::specimen_key(small_array());
    for (const std::string& o :
         {"packing.seed=2", "fibres.seed=2", "fibres.radius=4.5", "interface.beam=harmonic",
          "bonding.target_coordination=4.2", "matrix.beam_modulus=4e14", "specimen.thickness=0.5"})
        EXPECT_NE(study::specimen_key(small_array({o})), base) << o;
}

TEST(SpecimenCache, HandsOutWhatBuildSpecimenBuildsToEveryCaller) {
    study::SpecimenCache cache;
    const RunSettings strong = small_array(), weak = small_array({"interface.strength=150e6"});
    const Specimen reference = build_specimen(strong);
    std::vector<Specimen> got(4);
    std::vector<std::thread> callers;
    for (std::size_t k = 0; k < got.size(); ++k)
        callers.emplace_back([&, k] { got[k] = cache.get(k % 2 ? weak : strong); });
    for (auto& t : callers)
        t.join();
    for (const Specimen& s : got)
        expect_same_specimen(s, reference);
    // past its budget it keeps the two most recent and builds the others again, the same
    study::SpecimenCache small(1);
    for (const char* seed : {"packing.seed=3", "packing.seed=4", "packing.seed=5"})
        expect_same_specimen(small.get(small_array({seed})), build_specimen(small_array({seed})));
    expect_same_specimen(small.get(strong), reference);
}

// A build that throws (random fibres out of placement attempts) throws for every caller of its
// key.
TEST(SpecimenCache, ABuildThatThrowsThrowsForEveryCaller) {
    study::SpecimenCache cache;
    const RunSettings impossible = small_array(
        {"fibres.arrangement=random", "fibres.volume_fraction=0.4", "fibres.max_attempts=1"});
    EXPECT_ANY_THROW(build_specimen(impossible));
    EXPECT_ANY_THROW(cache.get(impossible));
    EXPECT_ANY_THROW(cache.get(impossible));
}
