// The study definition, its seeds and its folder (studies/). The runs through the command line
// (threads, shards, MPI, kills) are tests/check_study.py's.
#include "studies/runner.hpp"
#include "studies/study.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

namespace fs = std::filesystem;
using namespace cdem::study;

namespace {

const fs::path tiny = fs::path(CDEM_SOURCE_DIR) / "tests/data/study_tiny.toml";

// A study file in a fresh folder beside a copy of nothing: its case config is absolute.
fs::path write_study(const std::string& name, const std::string& body) {
    const fs::path dir = fs::temp_directory_path() / "cdem_test_study";
    fs::create_directories(dir);
    const fs::path file = dir / (name + ".toml");
    std::ofstream(file) << body;
    return file;
}

std::string case_block() {
    return "[[case]]\nname = \"single_fibre\"\nconfig = \"" CDEM_SOURCE_DIR
           "/configs/cases/single_fibre.toml\"\nset = [\"packing.disks=250\", "
           "\"fibres.radius=5.5\"]\n";
}

std::string error_of(const std::string& body) {
    try {
        load_study(write_study("bad", body));
    } catch (const StudyError& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST(StudySeeds, AreDerivedPerCaseRealisationAndStream) {
    StudyDefinition d;
    d.seed = 7;
    d.realisations = 6;
    std::set<std::int64_t> packings, layouts;
    for (std::int64_t r = 0; r < 6; ++r) {
        const auto s = realisation_seeds(d, "single_fibre", "default", r);
        EXPECT_EQ(s.packing, realisation_seeds(d, "single_fibre", "default", r).packing);
        EXPECT_GE(s.packing, 0);
        EXPECT_LE(s.packing, 9'000'000'000'000'000'000);
        packings.insert(s.packing);
        layouts.insert(s.fibre_layout);
        EXPECT_NE(s.packing, realisation_seeds(d, "dense_array", "default", r).packing);
    }
    EXPECT_EQ(packings.size(), 6u);
    EXPECT_EQ(layouts.size(), 6u);
    // Paired variants share seeds; unpaired ones do not.
    EXPECT_EQ(realisation_seeds(d, "c", "weak", 3).packing,
              realisation_seeds(d, "c", "strong", 3).packing);
    d.paired_variants = false;
    EXPECT_NE(realisation_seeds(d, "c", "weak", 3).packing,
              realisation_seeds(d, "c", "strong", 3).packing);
    // Another study seed, other seeds.
    d.paired_variants = true;
    StudyDefinition e = d;
    e.seed = 8;
    EXPECT_NE(realisation_seeds(d, "c", "v", 0).packing, realisation_seeds(e, "c", "v", 0).packing);
}

TEST(StudySeeds, VaryChoosesTheSourcesOfVariability) {
    StudyDefinition d;
    d.realisations = 6;
    d.vary = "packing";
    EXPECT_EQ(realisation_seeds(d, "c", "v", 0).fibre_layout,
              realisation_seeds(d, "c", "v", 5).fibre_layout);
    EXPECT_NE(realisation_seeds(d, "c", "v", 0).packing, realisation_seeds(d, "c", "v", 5).packing);
    d.vary = "fibre_layout";
    EXPECT_EQ(realisation_seeds(d, "c", "v", 0).packing, realisation_seeds(d, "c", "v", 5).packing);
    EXPECT_NE(realisation_seeds(d, "c", "v", 0).fibre_layout,
              realisation_seeds(d, "c", "v", 5).fibre_layout);
    // Nested: 2 layouts × 3 packings each; realisations 0–2 share layout 0, 3–5 layout 1.
    d.vary = "nested";
    d.layouts = 2;
    const auto layout = [&](std::int64_t r) {
        return realisation_seeds(d, "c", "v", r).fibre_layout;
    };
    EXPECT_EQ(layout(0), layout(2));
    EXPECT_EQ(layout(3), layout(5));
    EXPECT_NE(layout(2), layout(3));
    std::set<std::int64_t> packings;
    for (std::int64_t r = 0; r < 6; ++r)
        packings.insert(realisation_seeds(d, "c", "v", r).packing);
    EXPECT_EQ(packings.size(), 6u);
}

TEST(StudyFile, ResolvesCellsAndReadsBackFromItsDefinition) {
    const ResolvedStudy s = load_study(tiny);
    ASSERT_EQ(s.cells.size(), 2u);
    EXPECT_EQ(s.cells[0].variant, "strong");
    EXPECT_EQ(s.cells[1].variant, "impossible");
    EXPECT_EQ(s.hash.size(), 16u);
    // Materials inlined: the cell reads back without its material files.
    EXPECT_EQ(s.cells[0].config_toml.find("alumina.toml"), std::string::npos);
    const ResolvedStudy back = read_definition(s.text, "study.toml");
    EXPECT_EQ(back.hash, s.hash);
    ASSERT_EQ(back.cells.size(), 2u);
    EXPECT_EQ(back.cells[1].config_toml, s.cells[1].config_toml);
    EXPECT_EQ(back.definition.realisations, 4);
    // A realisation's settings carry its seeds.
    const auto seeds = realisation_seeds(s.definition, "single_fibre", "strong", 2);
    const cdem::RunSettings r = realisation_settings(s.cells[0], seeds);
    EXPECT_EQ(r.packing.seed, seeds.packing);
    EXPECT_EQ(r.fibres.seed, seeds.fibre_layout);
    EXPECT_EQ(r.packing.disks, 250);
    EXPECT_EQ(record_path(s.cells[0], 2), "records/single_fibre/strong/r000002.h5");
}

TEST(StudyFile, BadInputNamesTheFileKeyValueAndWhatIsAccepted) {
    const std::string head = "[study]\nname = \"s\"\n";
    std::string m = error_of(head + "realisations = 0\n" + case_block());
    EXPECT_NE(m.find("bad.toml:3"), std::string::npos) << m;
    EXPECT_NE(m.find("study.realisations = 0"), std::string::npos) << m;
    EXPECT_NE(m.find("[1, 1000000]"), std::string::npos) << m;
    m = error_of(head + "vary = \"everything\"\n" + case_block());
    EXPECT_NE(m.find("\"nested\""), std::string::npos) << m;
    m = error_of(head + "seeds = 3\n" + case_block());
    EXPECT_NE(m.find("unknown key 'study.seeds'"), std::string::npos) << m;
    m = error_of(head);
    EXPECT_NE(m.find("no [[case]]"), std::string::npos) << m;
    m = error_of(head + "vary = \"nested\"\nrealisations = 5\nlayouts = 2\n" + case_block());
    EXPECT_NE(m.find("multiple of study.layouts"), std::string::npos) << m;
    m = error_of(head + case_block() +
                 "[[variant]]\nname = \"w\"\nset = [\"interface.strenght=1\"]\n");
    EXPECT_NE(m.find("variant 'w'"), std::string::npos) << m;
    EXPECT_NE(m.find("interface.strenght"), std::string::npos) << m;
    m = error_of(head + case_block() + case_block());
    EXPECT_NE(m.find("given twice"), std::string::npos) << m;
    m = error_of("[study\n");
    EXPECT_NE(m.find("TOML syntax error"), std::string::npos) << m;
    m = error_of("[study]\nname = \"Bad Name\"\n" + case_block());
    EXPECT_NE(m.find("a-z"), std::string::npos) << m;
}

TEST(StudyFile, ReadsFromTextWithCaseConfigsRelativeToItsBase) {
    const fs::path base = fs::path(CDEM_SOURCE_DIR) / "configs/studies";
    const ResolvedStudy s = load_study_text(
        "[study]\nname = \"t\"\n[[case]]\nname = \"c\"\nconfig = \"../cases/single_fibre.toml\"\n",
        "text.toml", base);
    ASSERT_EQ(s.cells.size(), 1u);
    EXPECT_EQ(s.source, "text.toml");
    EXPECT_THROW(load_study_text("[study\n", "text.toml", base), StudyError);
}

// Inputs the fuzzer (tests/fuzz) found; each has its input in tests/fuzz/corpus/config.
TEST(StudyFile, AnIntegerTimeLimitBeyondTwoToThe53IsRead) {
    // toml++'s value<double>() is empty for it: it was dereferenced all the same.
    const ResolvedStudy s = load_study(write_study(
        "big_limit", "[study]\nname = \"s\"\ntime_limit = 9007199254740993\n" + case_block()));
    EXPECT_EQ(s.definition.time_limit, 9007199254740992.0);
}

TEST(StudyFile, ACaseConfigThatNeverEndsIsAnError) {
    if (!fs::exists("/dev/zero"))
        GTEST_SKIP() << "no /dev/zero";
    const std::string m =
        error_of("[study]\nname = \"s\"\n[[case]]\nname = \"c\"\nconfig = \"/dev/zero\"\n");
    EXPECT_NE(m.find("/dev/zero: longer than 16 MiB: not a config file"), std::string::npos) << m;
    EXPECT_NE(error_of("").find("no [study] table"), std::string::npos);
}

TEST(StudyFolder, HoldsOneStudyAndRefusesAnotherUnlessForced) {
    const fs::path dir = fs::temp_directory_path() / "cdem_test_study_folder";
    fs::remove_all(dir);
    const ResolvedStudy s = load_study(tiny);
    prepare_folder(s, dir, false);
    EXPECT_TRUE(fs::exists(dir / "study.toml"));
    prepare_folder(s, dir, false); // the same study: fine
    EXPECT_EQ(read_folder(dir).hash, s.hash);
    ResolvedStudy other = s;
    other.text += "# changed\n";
    other.hash = "0000000000000000";
    EXPECT_THROW(prepare_folder(other, dir, false), StudyError);
    EXPECT_NO_THROW(prepare_folder(other, dir, true));
    EXPECT_THROW(read_folder(dir / "nowhere"), StudyError);
    fs::remove_all(dir);
}

TEST(StudyFolder, PendingSkipsValidRecordsAndSetsAsideDamagedOnes) {
    const fs::path dir = fs::temp_directory_path() / "cdem_test_study_pending";
    fs::remove_all(dir);
    const ResolvedStudy s = load_study(tiny);
    prepare_folder(s, dir, false);
    EXPECT_EQ(pending(s, dir).size(), 8u);
    EXPECT_EQ(pending(s, dir, 1, 3).size(), 3u); // global ids 1, 4, 7
    for (int k = 0; k < 3; ++k)
        EXPECT_EQ(shard_size(s, k, 3), static_cast<std::int64_t>(pending(s, dir, k, 3).size()));
    // A realisation of the impossible variant: quick, and recorded as an error.
    const cdem::io::RecordStamp stamp = run_realisation(s, {1, 0}, dir);
    EXPECT_EQ(stamp.status, "error");
    EXPECT_NE(stamp.message.find("random sequential addition placed"), std::string::npos)
        << stamp.message;
    EXPECT_EQ(pending(s, dir).size(), 7u);
    // Not HDF5 under a record's name: set aside and pending again.
    const fs::path damaged = dir / record_path(s.cells[1], 1);
    std::ofstream(damaged) << "not a record";
    EXPECT_EQ(pending(s, dir).size(), 7u);
    EXPECT_TRUE(fs::exists(damaged.string() + ".corrupt"));
    EXPECT_FALSE(fs::exists(damaged));
    // A record of the same study under another realisation's name is not that realisation's.
    fs::copy_file(dir / record_path(s.cells[1], 0), damaged);
    EXPECT_EQ(pending(s, dir).size(), 7u);
    // set aside under the next free name: the first one set aside is kept
    EXPECT_TRUE(fs::exists(damaged.string() + ".2.corrupt"));
    EXPECT_TRUE(fs::exists(damaged.string() + ".corrupt"));
    const cdem::io::RecordCheck check = cdem::io::check_record(
        dir / record_path(s.cells[1], 0), "other", "single_fibre", "impossible", 0);
    EXPECT_FALSE(check.valid);
    EXPECT_NE(check.reason.find("another study"), std::string::npos) << check.reason;
    // collect: one valid record merged, the rest "missing".
    EXPECT_EQ(collect(dir).merged, 1);
    // collect leaves a damaged record as it is and reports it
    std::ofstream(damaged) << "not a record";
    const CollectOutcome merged = collect(dir);
    EXPECT_EQ(merged.merged, 1);
    ASSERT_EQ(merged.damaged.size(), 1u);
    EXPECT_EQ(merged.damaged[0].path, damaged);
    EXPECT_EQ(merged.damaged[0].reason, "not an HDF5 file");
    EXPECT_TRUE(fs::exists(damaged));
    fs::remove_all(dir);
}

TEST(StudyRealisation, ATimeLimitIsRecordedAsSuchNotFatal) {
    const fs::path dir = fs::temp_directory_path() / "cdem_test_study_time_limit";
    fs::remove_all(dir);
    ResolvedStudy s = load_study(tiny);
    s.definition.time_limit = 1e-6; // reached at the first progress report
    prepare_folder(s, dir, false);
    const cdem::io::RecordStamp stamp = run_realisation(s, {0, 0}, dir);
    EXPECT_EQ(stamp.status, "time_limit");
    EXPECT_NE(stamp.message.find("study.time_limit"), std::string::npos) << stamp.message;
    const cdem::io::RecordCheck check = cdem::io::check_record(dir / record_path(s.cells[0], 0),
                                                               s.hash, "single_fibre", "strong", 0);
    EXPECT_TRUE(check.valid) << check.reason;
    fs::remove_all(dir);
}
