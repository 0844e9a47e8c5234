// The study definition (sweeps, precision targets, cross-checks), its seeds, its folder and its
// rounds (studies/). The runs through the command line (threads, shards, MPI, kills) are
// tests/check_study.py's.
#include "io/study_reader.hpp"
#include "studies/runner.hpp"
#include "studies/study.hpp"

#include <gtest/gtest.h>

#include <cmath>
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

namespace {

// The tiny study's case (absolute config) with `extra` after [study]'s name and seed.
std::string study_with(const std::string& study_keys, const std::string& rest) {
    return "[study]\nname = \"s\"\nseed = 5\nrealisations = 3\n" + study_keys + case_block() + rest;
}

std::string variant(const std::string& name, const std::string& set) {
    return "[[variant]]\nname = \"" + name + "\"\nset = [" + set + "]\n";
}

} // namespace

TEST(StudySweep, ResolvesToTheCellsDefinitionAndHashOfItsVariantsWrittenOut) {
    const std::string sweeps = "[[sweep]]\nkey = \"interface.strength\"\nvalues = [150e6, 450e6]\n"
                               "labels = [\"weak\", \"strong\"]\n"
                               "[[sweep]]\nkey = \"fibres.radius\"\nvalues = [5.5, 6]\n";
    const ResolvedStudy swept = load_study(write_study("swept", study_with("", sweeps)));
    // the grid, the first sweep slowest; default labels from the key's last part and the value
    const std::string written =
        variant("weak_radius_5p5", "\"interface.strength=150e6\", \"fibres.radius=5.5\"") +
        variant("weak_radius_6", "\"interface.strength=1.5e8\", \"fibres.radius=6\"") +
        variant("strong_radius_5p5", "\"interface.strength=450000000\", \"fibres.radius=5.5\"") +
        variant("strong_radius_6", "\"interface.strength=4.5e+08\", \"fibres.radius=6.0\"");
    const ResolvedStudy twin = load_study(write_study("written", study_with("", written)));
    ASSERT_EQ(swept.cells.size(), 4u);
    for (std::size_t k = 0; k < 4; ++k) {
        EXPECT_EQ(swept.cells[k].variant, twin.cells[k].variant);
        EXPECT_EQ(swept.cells[k].config_toml, twin.cells[k].config_toml);
    }
    EXPECT_EQ(swept.text, twin.text);
    EXPECT_EQ(swept.hash, twin.hash);
    // each point's set: key=value, values in their shortest exact form
    ASSERT_EQ(swept.definition.variants.size(), 4u);
    EXPECT_EQ(swept.definition.variants[1].overrides,
              (std::vector<std::string>{"interface.strength=1.5e+08", "fibres.radius=6"}));
    const cdem::RunSettings s = realisation_settings(swept.cells[2], {1, 2});
    EXPECT_EQ(s.interface.strength, 450e6);
    EXPECT_EQ(s.fibres.radius, 5.5);
}

TEST(StudySweep, CombinesWithVariantsAsAProduct) {
    const std::string rest = variant("qs", "\"loading.solver=quasi-static\"") +
                             variant("explicit", "") +
                             "[[sweep]]\nkey = \"interface.strength\"\nvalues = [150e6, 450e6]\n"
                             "labels = [\"weak\", \"strong\"]\n";
    const ResolvedStudy s = load_study(write_study("product", study_with("", rest)));
    std::vector<std::string> names;
    for (const Cell& c : s.cells)
        names.push_back(c.variant);
    EXPECT_EQ(names, (std::vector<std::string>{"qs_weak", "qs_strong", "explicit_weak",
                                               "explicit_strong"}));
    const cdem::RunSettings qs = realisation_settings(s.cells[1], {1, 2});
    EXPECT_EQ(qs.loading.solver, "quasi-static");
    EXPECT_EQ(qs.interface.strength, 450e6);
    // a string value is quoted in the point's set, and its default label is made of [a-z0-9_]
    const ResolvedStudy t = load_study(
        write_study("strings", study_with("", "[[sweep]]\nkey = \"loading.solver\"\n"
                                              "values = [\"dynamic\", \"quasi-static\"]\n")));
    ASSERT_EQ(t.cells.size(), 2u);
    EXPECT_EQ(t.cells[1].variant, "solver_quasi_static");
    EXPECT_EQ(t.definition.variants[1].overrides,
              (std::vector<std::string>{"loading.solver=\"quasi-static\""}));
}

TEST(StudySweep, BadSweepsNameTheFileLineKeyValueAndWhatIsAccepted) {
    const auto sweep = [](const std::string& body) {
        return error_of(study_with("", "[[sweep]]\n" + body));
    };
    std::string m = sweep("key = \"interface.strenght\"\nvalues = [1.0]\n");
    EXPECT_NE(m.find("bad.toml:"), std::string::npos) << m;
    EXPECT_NE(m.find("sweep.key = \"interface.strenght\": expected a config key"),
              std::string::npos)
        << m;
    m = sweep("key = \"interface.strength\"\nvalues = []\n");
    EXPECT_NE(m.find("sweep.values"), std::string::npos) << m;
    m = sweep("key = \"interface.strength\"\nvalues = [[1.0]]\n");
    EXPECT_NE(m.find("a number, a string or a boolean"), std::string::npos) << m;
    m = sweep("key = \"interface.strength\"\nvalues = [1.0, 2.0]\nlabels = [\"a\"]\n");
    EXPECT_NE(m.find("an array of 2 names"), std::string::npos) << m;
    m = sweep("key = \"interface.strength\"\nvalues = [1.0, 2.0]\nlabels = [\"a\", \"A\"]\n");
    EXPECT_NE(m.find("sweep.labels[] = \"A\""), std::string::npos) << m;
    m = sweep("key = \"interface.strength\"\nvalues = [2.0, 2.0]\n");
    EXPECT_NE(m.find("sweep.values[] = 2.0: expected values whose labels differ "
                     "(\"strength_2p0\" is value 1's too): give sweep.labels"),
              std::string::npos)
        << m;
    m = sweep("key = \"packing.seed\"\nvalues = [1, 2]\n");
    EXPECT_NE(m.find("derive from study.seed"), std::string::npos) << m;
    m = sweep("key = \"interface.strength\"\nvalues = [1.0]\n"
              "[[sweep]]\nkey = \"interface.strength\"\nvalues = [2.0]\n");
    EXPECT_NE(m.find("each key once"), std::string::npos) << m;
    m = sweep("key = \"interface.strength\"\nvalues = [1.0]\nvalue = 3\n");
    EXPECT_NE(m.find("unknown key 'sweep.value'; accepted: key, values, labels"), std::string::npos)
        << m;
    m = error_of(study_with("", variant("w", "\"interface.strength=1e8\"") +
                                    "[[sweep]]\nkey = \"interface.strength\"\nvalues = [2e8]\n"));
    EXPECT_NE(m.find("[[variant]] 'w' sets it too"), std::string::npos) << m;
    // a value the key refuses: the cell, the sweep it came from and the config's message
    m = sweep("key = \"interface.strength\"\nvalues = [-1.0]\n");
    EXPECT_NE(m.find("variant 'strength_m1p0' (from the [[sweep]] at "), std::string::npos) << m;
    EXPECT_NE(m.find("out of range"), std::string::npos) << m;
    m = sweep("key = \"interface.strength\"\nvalues = [1.0]\nlabels = [\"" + std::string(60, 'a') +
              "\"]\n[[sweep]]\nkey = \"fibres.radius\"\nvalues = [5.5]\n");
    EXPECT_NE(m.find("give shorter sweep.labels"), std::string::npos) << m;
}

TEST(StudyPrecision, IsPartOfTheDefinitionAndItsHash) {
    const std::string target = "[study.precision]\nquantities = [\"peak_load\", "
                               "\"first_mechanism=interface_onset\"]\nrelative_half_width = 0.1\n"
                               "round = 2\nmax_realisations = 9\n";
    const ResolvedStudy s = load_study(write_study("precision", study_with(target, "")));
    ASSERT_TRUE(s.definition.precision);
    const PrecisionTarget& p = *s.definition.precision;
    EXPECT_EQ(p.quantities,
              (std::vector<std::string>{"peak_load", "first_mechanism=interface_onset"}));
    EXPECT_EQ(p.relative_half_width, 0.1);
    EXPECT_EQ(p.proportion_half_width, 0.10); // the defaults
    EXPECT_EQ(p.level, 0.95);
    EXPECT_EQ(p.round, 2);
    EXPECT_EQ(p.max_realisations, 9);
    EXPECT_NE(s.text.find("[study.precision]"), std::string::npos) << s.text;
    const ResolvedStudy back = read_definition(s.text, "study.toml");
    ASSERT_TRUE(back.definition.precision);
    EXPECT_EQ(back.definition.precision->quantities, p.quantities);
    EXPECT_EQ(back.hash, s.hash);
    EXPECT_EQ(most_realisations(s.definition, s.cells[0]), 9);
    EXPECT_EQ(first_round(s.definition, s.cells[0]), 3);
    const ResolvedStudy plain = load_study(write_study("plain", study_with("", "")));
    EXPECT_NE(plain.hash, s.hash);
    EXPECT_EQ(plain.text.find("precision"), std::string::npos);
    // shards cannot see each other's results
    RunOptions sharded;
    sharded.shards = 2;
    EXPECT_THROW(check_options(s, sharded), StudyError);
    EXPECT_NO_THROW(check_options(plain, sharded));
}

TEST(StudyPrecision, BadTargetsNameTheFileLineKeyValueAndWhatIsAccepted) {
    const auto target = [](const std::string& body) {
        return error_of(study_with("[study.precision]\n" + body, ""));
    };
    std::string m = target("quantities = [\"peak_load\"]\n");
    EXPECT_NE(m.find("needs quantities and max_realisations"), std::string::npos) << m;
    m = target("quantities = [\"peak_load\"]\nmax_realisations = 2\n");
    EXPECT_NE(m.find("study.precision.max_realisations = 2: expected at least study.realisations"),
              std::string::npos)
        << m;
    m = target("quantities = [\"status=failed\"]\nmax_realisations = 9\n");
    EXPECT_NE(m.find("not a bookkeeping column"), std::string::npos) << m;
    m = target("quantities = [\"Peak load\"]\nmax_realisations = 9\n");
    EXPECT_NE(m.find("bad.toml:"), std::string::npos) << m;
    EXPECT_NE(m.find("study.precision.quantities[] = \"Peak load\": expected \"column\""),
              std::string::npos)
        << m;
    m = target("quantities = [\"first_mechanism=\"]\nmax_realisations = 9\n");
    EXPECT_NE(m.find("a value without spaces"), std::string::npos) << m;
    m = target("quantities = [\"peak_load\", \"peak_load\"]\nmax_realisations = 9\n");
    EXPECT_NE(m.find("each quantity once"), std::string::npos) << m;
    m = target("quantities = []\nmax_realisations = 9\n");
    EXPECT_NE(m.find("an array of quantities"), std::string::npos) << m;
    m = target("quantities = [\"peak_load\"]\nmax_realisations = 9\nlevel = 1.0\n");
    EXPECT_NE(m.find("study.precision.level = 1.0: expected a number in (0, 1)"), std::string::npos)
        << m;
    m = target("quantities = [\"peak_load\"]\nmax_realisations = 9\nproportion_half_width = 0.6\n");
    EXPECT_NE(m.find("(0, 0.5]"), std::string::npos) << m;
    m = target("quantities = [\"peak_load\"]\nmax_realisations = 9\nrelative_half_width = 0\n");
    EXPECT_NE(m.find("a number > 0"), std::string::npos) << m;
    m = target("quantities = [\"peak_load\"]\nmax_realisations = 9\nrounds = 2\n");
    EXPECT_NE(m.find("unknown key 'study.precision.rounds'; accepted: quantities"),
              std::string::npos)
        << m;
    // nested designs: every layout gets all its packings
    m = error_of("[study]\nname = \"s\"\nrealisations = 4\nvary = \"nested\"\nlayouts = 2\n"
                 "[study.precision]\nquantities = [\"peak_load\"]\nround = 3\n"
                 "max_realisations = 10\n" +
                 case_block());
    EXPECT_NE(m.find("multiples of the packings per layout (2)"), std::string::npos) << m;
}

TEST(StudyPrecision, NumericQuantitiesUseTheMeansTIntervalAgainstHandComputedValues) {
    PrecisionTarget t;
    t.quantities = {"x", "y"};
    t.relative_half_width = 0.66; // 1.963 ≤ 0.66 · 3 = 1.98
    NumberColumns numbers{{"x", {1, 2, 3, 4, 5}}, {"y", {1, NAN, 2, 3, 4, 5}}};
    std::vector<QuantityPrecision> p = precision_of(t, numbers, {});
    ASSERT_EQ(p.size(), 2u);
    // scipy.stats.t.interval(0.95, 4, 3, sqrt(2.5)/sqrt(5)) = (1.036756838522439, 4.96324316...)
    EXPECT_NEAR(p[0].half_width, 1.9632431614775607, 1e-12);
    EXPECT_EQ(p[0].n, 5u);
    EXPECT_EQ(p[0].estimate, 3.0);
    EXPECT_NEAR(p[0].target, 1.98, 1e-15);
    EXPECT_TRUE(p[0].reached);
    // NaN dropped: the same five values
    EXPECT_EQ(p[1].n, 5u);
    EXPECT_EQ(p[1].half_width, p[0].half_width);
    t.relative_half_width = 0.65;
    EXPECT_FALSE(precision_of(t, numbers, {})[0].reached);
    // at the border: {10, 10.2, 9.9, 10.1} at 90 %, t-interval half-width 0.15190895650934877
    // (SciPy), against 1.5 % and 1.52 % of the mean 10.05 (0.15075 and 0.15276)
    t.quantities = {"z"};
    t.level = 0.90;
    numbers = {{"z", {10.0, 10.2, 9.9, 10.1}}};
    t.relative_half_width = 0.015;
    p = precision_of(t, numbers, {});
    EXPECT_NEAR(p[0].half_width, 0.15190895650934877, 1e-12);
    EXPECT_FALSE(p[0].reached);
    t.relative_half_width = 0.0152;
    EXPECT_TRUE(precision_of(t, numbers, {})[0].reached);
    EXPECT_TRUE(all_reached(precision_of(t, numbers, {})));
    // one value has no interval: never reached
    numbers = {{"z", {10.0, NAN}}};
    p = precision_of(t, numbers, {});
    EXPECT_EQ(p[0].n, 1u);
    EXPECT_TRUE(std::isnan(p[0].half_width));
    EXPECT_FALSE(p[0].reached);
}

TEST(StudyPrecision, ProportionsUseWilsonsIntervalAgainstHandComputedValues) {
    PrecisionTarget t;
    t.quantities = {"first_mechanism=interface_onset"};
    t.proportion_half_width = 0.25;
    std::vector<std::string> mechanisms(10, "matrix_failure");
    mechanisms[1] = mechanisms[4] = mechanisms[8] = "interface_onset";
    TextColumns texts{{"first_mechanism", mechanisms}};
    std::vector<QuantityPrecision> p = precision_of(t, {}, texts);
    // scipy.stats.binomtest(3, 10).proportion_ci(method="wilson"): (0.10779126740630102,
    // 0.6032218525388546)
    EXPECT_TRUE(p[0].proportion);
    EXPECT_EQ(p[0].n, 10u);
    EXPECT_EQ(p[0].estimate, 0.3);
    EXPECT_NEAR(p[0].half_width, 0.2477152925662768, 1e-12);
    EXPECT_TRUE(p[0].reached);
    t.proportion_half_width = 0.24;
    EXPECT_FALSE(precision_of(t, {}, texts)[0].reached);
    // 7 of 7: half-width 0.1771652175333437
    texts = {{"first_mechanism", std::vector<std::string>(7, "interface_onset")}};
    p = precision_of(t, {}, texts);
    EXPECT_NEAR(p[0].half_width, 0.1771652175333437, 1e-12);
    EXPECT_EQ(p[0].estimate, 1.0);
    // none: never reached
    texts = {{"first_mechanism", {}}};
    EXPECT_FALSE(precision_of(t, {}, texts)[0].reached);
}

TEST(StudyPrecision, AQuantityOfTheWrongKindOrAbsentSaysSo) {
    PrecisionTarget t;
    t.quantities = {"first_mechanism", "peak_load=3", "nowhere"};
    const NumberColumns numbers{{"peak_load", {1.0, 2.0}}};
    const TextColumns texts{{"first_mechanism", {"a", "b"}}};
    const std::vector<QuantityPrecision> p = precision_of(t, numbers, texts);
    EXPECT_FALSE(p[0].found);
    EXPECT_NE(p[0].problem.find("first_mechanism=VALUE"), std::string::npos) << p[0].problem;
    EXPECT_FALSE(p[1].found);
    EXPECT_NE(p[1].problem.find("a numeric column"), std::string::npos) << p[1].problem;
    EXPECT_EQ(p[2].problem, "no such column");
    EXPECT_FALSE(all_reached(p));
}

TEST(StudyPrecision, OverAStudyFilesCellUsesTheRealisationsThatRan) {
    cdem::io::StudyCellData cell;
    cell.realisations = 6;
    cell.texts["status"] = {"failed", "error", "failed", "max_strain", "time_limit", "failed"};
    cell.texts["first_mechanism"] = {"interface_onset", "", "matrix_failure",
                                     "interface_onset", "", "matrix_failure"};
    // the rows that did not run hold values that would change every number
    cell.numbers["peak_load"] = {1, 1e9, 2, 3, -1e9, 5};
    PrecisionTarget t;
    t.quantities = {"peak_load", "first_mechanism=interface_onset"};
    const std::vector<QuantityPrecision> p = precision_of(t, cell);
    const NumberColumns numbers{{"peak_load", {1, 2, 3, 5}}};
    const TextColumns texts{
        {"first_mechanism",
         {"interface_onset", "matrix_failure", "interface_onset", "matrix_failure"}}};
    const std::vector<QuantityPrecision> q = precision_of(t, numbers, texts);
    ASSERT_EQ(p.size(), 2u);
    for (std::size_t k = 0; k < 2; ++k) {
        EXPECT_EQ(p[k].n, 4u);
        EXPECT_EQ(p[k].estimate, q[k].estimate);
        EXPECT_EQ(p[k].half_width, q[k].half_width);
    }
    EXPECT_EQ(p[1].estimate, 0.5);
}

namespace {

// A precision study of one cell whose realisation r has x = values[r] (status from `statuses`,
// "failed" when not given), run through RoundPlan as the runner does: items recorded in order.
struct SyntheticStudy {
    ResolvedStudy study;
    std::vector<double> values;
    std::vector<std::string> statuses;
    std::set<std::int64_t> recorded;

    explicit SyntheticStudy(std::vector<double> v) : values(std::move(v)) {
        study.source = "synthetic.toml";
        study.definition.realisations = 3;
        PrecisionTarget t;
        t.quantities = {"x"};
        t.relative_half_width = 0.05;
        t.round = 2;
        t.max_realisations = 9;
        study.definition.precision = t;
        study.cells = {{"c", "v", "", ""}};
    }
    RoundPlan plan() {
        return RoundPlan(
            study, [this](std::size_t, std::int64_t r) { return recorded.contains(r); },
            [this](std::size_t, std::int64_t r) {
                cdem::io::RecordSummary s;
                const auto k = static_cast<std::size_t>(r);
                s.stamp.status = k < statuses.size() ? statuses[k] : "failed";
                s.numbers["x"] = values.at(k);
                return s;
            });
    }
    // Runs to the end, or `stop_after` realisations; returns the realisations run, in order.
    std::vector<std::int64_t> run(RoundPlan& p, std::size_t stop_after = 1000) {
        std::vector<WorkItem> queue = p.start();
        std::vector<std::int64_t> ran;
        while (!queue.empty() && ran.size() < stop_after) {
            const WorkItem item = queue.front();
            queue.erase(queue.begin());
            recorded.insert(item.realisation);
            ran.push_back(item.realisation);
            for (const WorkItem& w : p.recorded(item))
                queue.push_back(w);
        }
        return ran;
    }
};

} // namespace

TEST(StudyRounds, ACellRunsRoundsUntilItsTargetOrItsCap) {
    // spread values: at 3, 5, 7 the half-width is above 5 % of the mean; at 9 the cap
    SyntheticStudy wide({10, 20, 30, 10, 20, 30, 10, 20, 30, 99});
    RoundPlan p = wide.plan();
    EXPECT_EQ(wide.run(p), (std::vector<std::int64_t>{0, 1, 2, 3, 4, 5, 6, 7, 8}));
    EXPECT_EQ(p.cells()[0].count, 9);
    EXPECT_EQ(p.cells()[0].round, 4);
    EXPECT_FALSE(p.cells()[0].open);
    EXPECT_EQ(p.cells()[0].stopped, "max_realisations");
    EXPECT_EQ(p.most_rounds(), 4);
    // close values: reached after the first round
    SyntheticStudy close({10.0, 10.1, 9.9});
    RoundPlan q = close.plan();
    EXPECT_EQ(close.run(q).size(), 3u);
    EXPECT_EQ(q.cells()[0].stopped, "targets_reached");
    // reached in the second round: 3 values wide apart, then two that bring the interval in
    // (t_{4,.975} s/√5 for {10, 10.4, 10, 10.2, 10.2}: 0.21 ≤ 0.51)
    SyntheticStudy second({10, 10.4, 10, 10.2, 10.2, 50, 50});
    second.study.definition.precision->relative_half_width = 0.05;
    RoundPlan r = second.plan();
    // at 3: t_{2,.975} · 0.231 / √3 = 0.574 > 0.05 · 10.13 = 0.507: one more round
    EXPECT_EQ(second.run(r).size(), 5u);
    EXPECT_EQ(r.cells()[0].stopped, "targets_reached");
    EXPECT_EQ(r.cells()[0].round, 2);
}

TEST(StudyRounds, AResumedStudyReplaysTheSameDecisions) {
    const std::vector<double> v{10, 20, 30, 10, 20, 30, 10, 20, 30};
    SyntheticStudy straight(v);
    RoundPlan a = straight.plan();
    const std::vector<std::int64_t> all = straight.run(a);
    for (std::size_t killed_after = 1; killed_after < all.size(); ++killed_after) {
        SyntheticStudy s(v);
        RoundPlan first = s.plan();
        (void)s.run(first, killed_after); // killed: the records written so far stay
        RoundPlan resumed = s.plan();
        const std::vector<std::int64_t> rest = s.run(resumed);
        EXPECT_EQ(s.recorded.size(), all.size()) << "killed after " << killed_after;
        EXPECT_EQ(rest.size(), all.size() - killed_after);
        EXPECT_EQ(resumed.cells()[0].count, a.cells()[0].count);
        EXPECT_EQ(resumed.cells()[0].stopped, a.cells()[0].stopped);
    }
}

TEST(StudyRounds, ACellWhereNothingRanStopsAndAnUnknownQuantityIsAnError) {
    SyntheticStudy none({1, 2, 3});
    none.statuses = {"error", "error", "error"};
    RoundPlan p = none.plan();
    EXPECT_EQ(none.run(p).size(), 3u);
    EXPECT_EQ(p.cells()[0].stopped, "none_ran");
    SyntheticStudy typo({1, 2, 3});
    typo.study.definition.precision->quantities = {"y"};
    RoundPlan q = typo.plan();
    try {
        typo.run(q);
        ADD_FAILURE() << "no error for a quantity the records do not have";
    } catch (const StudyError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("synthetic.toml: study.precision.quantities: \"y\": no such column"),
                  std::string::npos)
            << m;
        EXPECT_NE(m.find("a numeric column (x)"), std::string::npos) << m;
    }
}

TEST(StudyCrossCheck, CompanionCellsRunTheirParentsFirstRealisationsOnTheSameSeeds) {
    const std::string check = "[study.cross_check]\nname = \"explicit\"\nrealisations = 2\n"
                              "set = [\"loading.solver=quasi-static\"]\n";
    for (const bool paired : {true, false}) {
        const std::string keys =
            std::string("paired_variants = ") + (paired ? "true" : "false") + "\n" + check;
        const ResolvedStudy s = load_study(
            write_study("cross", study_with(keys, variant("weak", "\"interface.strength=150e6\"") +
                                                      variant("strong", ""))));
        ASSERT_EQ(s.cells.size(), 4u);
        EXPECT_EQ(s.cells[1].variant, "weak_explicit");
        EXPECT_EQ(s.cells[1].cross_check_of, "weak");
        EXPECT_EQ(s.cells[3].variant, "strong_explicit");
        EXPECT_EQ(s.cells[3].cross_check_of, "strong");
        EXPECT_TRUE(s.cells[0].cross_check_of.empty());
        EXPECT_EQ(first_round(s.definition, s.cells[1]), 2);
        EXPECT_EQ(most_realisations(s.definition, s.cells[1]), 2);
        EXPECT_EQ(first_round(s.definition, s.cells[0]), 3);
        for (std::size_t parent : {0u, 2u})
            for (std::int64_t r = 0; r < 2; ++r) {
                const RealisationSeeds a = realisation_seeds(s.definition, s.cells[parent], r);
                const RealisationSeeds b = realisation_seeds(s.definition, s.cells[parent + 1], r);
                EXPECT_EQ(a.packing, b.packing);
                EXPECT_EQ(a.fibre_layout, b.fibre_layout);
            }
        // unpaired variants keep their own seeds, the companion its parent's
        EXPECT_EQ(realisation_seeds(s.definition, s.cells[0], 0).packing ==
                      realisation_seeds(s.definition, s.cells[2], 0).packing,
                  paired);
        // the companion's config: the variant's, then the cross-check's set
        const cdem::RunSettings c = realisation_settings(s.cells[1], {1, 2});
        EXPECT_EQ(c.loading.solver, "quasi-static");
        EXPECT_EQ(c.interface.strength, 150e6);
        EXPECT_EQ(realisation_settings(s.cells[0], {1, 2}).loading.solver, "dynamic");
        EXPECT_EQ(record_path(s.cells[1], 1), "records/single_fibre/weak_explicit/r000001.h5");
        // the definition holds the cross-check and the companions' parents, and reads back
        const ResolvedStudy back = read_definition(s.text, "study.toml");
        EXPECT_EQ(back.hash, s.hash);
        ASSERT_EQ(back.cells.size(), 4u);
        EXPECT_EQ(back.cells[3].cross_check_of, "strong");
        ASSERT_TRUE(back.definition.cross_check);
        EXPECT_EQ(back.definition.cross_check->name, "explicit");
        EXPECT_EQ(back.definition.variants.size(), 2u);
    }
}

TEST(StudyCrossCheck, BadCrossChecksNameTheFileKeyValueAndWhatIsAccepted) {
    std::string m = error_of(study_with("[study.cross_check]\nname = \"x\"\nrealisations = 4\n"
                                        "set = [\"loading.solver=quasi-static\"]\n",
                                        ""));
    EXPECT_NE(m.find("study.cross_check.realisations = 4: expected at most study.realisations"),
              std::string::npos)
        << m;
    m = error_of(study_with("[study.cross_check]\nname = \"x\"\nrealisations = 1\n", ""));
    EXPECT_NE(m.find("needs set"), std::string::npos) << m;
    m = error_of(study_with("[study.cross_check]\nname = \"X\"\nrealisations = 1\n", ""));
    EXPECT_NE(m.find("study.cross_check.name = \"X\""), std::string::npos) << m;
    m = error_of(study_with("[study.cross_check]\nname = \"x\"\nrealisations = 1\nset = "
                            "[\"loading.solver=quasi-static\"]\n",
                            variant("a", "") + variant("a_x", "")));
    EXPECT_NE(m.find("a variant of the study already"), std::string::npos) << m;
    m = error_of(study_with("[study.cross_check]\nname = \"x\"\nrealisations = 1\nset = "
                            "[\"loading.solver=explicit\"]\n",
                            ""));
    EXPECT_NE(m.find("variant 'default_x' (from the [study.cross_check])"), std::string::npos) << m;
    m = error_of(study_with("[study.cross_check]\nname = \"x\"\ncount = 1\n", ""));
    EXPECT_NE(m.find("unknown key 'study.cross_check.count'"), std::string::npos) << m;
    // a definition whose companion names no parent is not one cdem wrote
    const ResolvedStudy s = load_study(write_study(
        "cross_ok", study_with("[study.cross_check]\nname = \"x\"\nrealisations = 1\nset = "
                               "[\"loading.solver=quasi-static\"]\n",
                               "")));
    std::string text = s.text;
    const auto at = text.find("cross_check_of = 'default'");
    ASSERT_NE(at, std::string::npos) << text;
    text.replace(at, 26, "cross_check_of = 'nothing'");
    EXPECT_THROW(read_definition(text, "study.toml"), StudyError);
}
