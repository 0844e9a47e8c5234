// Configuration (config/): every kind of bad input gets a message naming where (file, line and
// column, or the --set argument), the key, the value and what is accepted.
#include "config/keys.hpp"
#include "config/load.hpp"
#include "config/material_file.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

using cdem::config::ConfigError;

// The message of the ConfigError that loading `text` throws, or "" when it loads.
std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
    try {
        cdem::config::load_text(text, "cfg.toml", overrides);
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

TEST(Config, DefaultsRoundTripThroughTheirTomlExactly) {
    const auto defaults = cdem::config::defaults();
    const std::string text = cdem::config::to_toml(defaults, true);
    const auto back = cdem::config::load_text(text, "defaults.toml");
    EXPECT_EQ(cdem::config::to_toml(back, false), cdem::config::to_toml(defaults, false));
}

TEST(Config, NumbersRoundTripBitForBit) {
    auto s = cdem::config::defaults();
    s.solver.damping.local = 0.1 + 0.2; // not a short decimal
    s.matrix.beam_modulus = 1.0 / 3.0 * 1e12;
    const auto back = cdem::config::load_text(cdem::config::to_toml(s, false), "x.toml");
    EXPECT_EQ(back.solver.damping.local, s.solver.damping.local);
    EXPECT_EQ(back.matrix.beam_modulus, s.matrix.beam_modulus);
}

TEST(Config, EveryKeyIsDocumentedAndItsDefaultIsAccepted) {
    cdem::RunSettings s{};
    for (const auto& key : cdem::config::declare_keys(s)) {
        EXPECT_FALSE(key.doc.empty()) << key.path;
        EXPECT_FALSE(key.unit.empty()) << key.path;
        EXPECT_NE(key.path.find('.'), std::string::npos) << key.path;
        if (const auto* d = std::get_if<double>(&key.default_value)) {
            EXPECT_TRUE(key.range.contains(*d)) << key.path;
        }
        if (const auto* i = std::get_if<std::int64_t>(&key.default_value)) {
            EXPECT_TRUE(key.range.contains_integer(*i)) << key.path;
        }
    }
}

TEST(Config, FileKeysOverrideDefaults) {
    const auto s = cdem::config::load_text("[solver]\nlocal_damping = 0.5\n[loading]\nsteps = 7\n",
                                           "cfg.toml");
    EXPECT_EQ(s.solver.damping.local, 0.5);
    EXPECT_EQ(s.loading.steps, 7);
    EXPECT_EQ(s.solver.time_step_safety, cdem::config::defaults().solver.time_step_safety);
}

TEST(Config, IntegersAreAcceptedWhereFloatsAreExpected) {
    const auto s = cdem::config::load_text("[matrix]\nbeam_modulus = 2\n", "cfg.toml");
    EXPECT_EQ(s.matrix.beam_modulus, 2.0);
}

TEST(Config, SyntaxErrorNamesFileLineAndColumn) {
    const auto e = error_of("[solver]\nlocal_damping = = 0.5\n");
    EXPECT_CONTAINS(e, "cfg.toml:2:");
    EXPECT_CONTAINS(e, "TOML syntax error");
}

TEST(Config, UnknownKeyIsNamedWithItsLineAndTheNearestSpelling) {
    const auto e = error_of("[solver]\nlocal_dampin = 0.5\n");
    EXPECT_CONTAINS(e, "cfg.toml:2:1: ");
    EXPECT_CONTAINS(e, "unknown key 'solver.local_dampin'");
    EXPECT_CONTAINS(e, "did you mean 'solver.local_damping'");
    EXPECT_CONTAINS(e, "accepted keys:");
}

TEST(Config, UnknownTableIsAnUnknownKey) {
    const auto e = error_of("[solvr]\nlocal_damping = 0.5\n");
    EXPECT_CONTAINS(e, "cfg.toml:1:2: unknown key 'solvr'");
}

TEST(Config, WrongTypeNamesKeyValueAndExpectedType) {
    const auto e = error_of("[solver]\nlocal_damping = \"high\"\n");
    EXPECT_CONTAINS(e, "cfg.toml:2:17: ");
    EXPECT_CONTAINS(e, "key 'solver.local_damping' expects a number, got string \"high\"");
}

TEST(Config, FloatWhereAnIntegerIsExpected) {
    const auto e = error_of("[loading]\nsteps = 2.5\n");
    EXPECT_CONTAINS(e, "key 'loading.steps' expects an integer, got float 2.5");
}

TEST(Config, OutOfRangeNamesValueUnitAndAcceptedRange) {
    const auto e = error_of("[solver]\nlocal_damping = 1.5\n");
    EXPECT_CONTAINS(e, "cfg.toml:2:");
    EXPECT_CONTAINS(e, "key 'solver.local_damping' = 1.5 is out of range");
    EXPECT_CONTAINS(e, "accepted: 0.0 <= value < 1.0");
}

TEST(Config, NonPositiveModulusIsRejected) {
    EXPECT_CONTAINS(error_of("[matrix]\nbeam_modulus = -1e9\n"),
                    "key 'matrix.beam_modulus' = -1e+09 Pa is out of range; accepted: 0.0 < value");
    EXPECT_CONTAINS(error_of("[matrix]\nbeam_modulus = 0\n"), "out of range");
}

TEST(Config, NotANumberIsRejected) {
    EXPECT_CONTAINS(error_of("[solver]\nlocal_damping = nan\n"), "out of range");
    EXPECT_CONTAINS(error_of("[specimen]\ndisk_radius = inf\n"), "out of range");
}

TEST(Config, IntegerOutOfRange) {
    EXPECT_CONTAINS(
        error_of("[specimen]\nrows = 1\n"),
        "key 'specimen.rows' = 1 rows is out of range; accepted: 2 <= value <= 1000000, integer");
}

TEST(Config, ChoiceListsTheAcceptedValues) {
    const auto e = error_of("[specimen]\nkind = \"hexagonal\"\n");
    EXPECT_CONTAINS(
        e, "key 'specimen.kind' = \"hexagonal\" is not accepted; accepted: \"triangular_lattice\"");
}

TEST(Config, ValueWhereATableIsExpected) {
    EXPECT_CONTAINS(error_of("solver = 3\n"), "'solver' must be a table [solver], got integer 3");
}

TEST(Config, SetOverridesAfterTheFile) {
    const auto s =
        cdem::config::load_text("[solver]\nlocal_damping = 0.5\n", "cfg.toml",
                                {"solver.local_damping=0.25", "specimen.kind=triangular_lattice"});
    EXPECT_EQ(s.solver.damping.local, 0.25);
}

TEST(Config, SetErrorsNameTheArgument) {
    EXPECT_CONTAINS(error_of("", {"solver.local_damping=2"}),
                    "--set solver.local_damping=2: key 'solver.local_damping' = 2 is out of range");
    EXPECT_CONTAINS(error_of("", {"solver.damping=0.5"}),
                    "--set solver.damping=0.5: unknown key 'solver.damping'");
    EXPECT_CONTAINS(error_of("", {"loading.steps"}), "--set loading.steps: expected key=value");
    EXPECT_CONTAINS(
        error_of("", {"loading.steps=many"}),
        "--set loading.steps=many: key 'loading.steps' expects an integer, got string \"many\"");
}

TEST(Config, MissingFileIsNamed) {
    try {
        cdem::config::load_file("/nonexistent/cdem.toml");
        FAIL() << "no error";
    } catch (const ConfigError& e) {
        EXPECT_CONTAINS(e.what(), "/nonexistent/cdem.toml: cannot open the config file");
    }
}

TEST(Config, ShippedConfigsLoad) {
    for (const char* config : {"demo/lattice_tension.toml", "packing/default.toml",
                               "calibration/alumina.toml", "calibration/aluminium.toml"})
        EXPECT_NO_THROW(
            cdem::config::load_file(std::string(CDEM_SOURCE_DIR) + "/configs/" + config))
            << config;
}

// --- material files (config/material_file.hpp) ---------------------------------------------

// A material file as `cdem calibrate` writes it, from a hand-made result.
std::string material_text(double modulus, double radius_ratio, double strength) {
    static cdem::RunSettings settings = cdem::config::defaults();
    static cdem::CalibrationResult result;
    result.ok = true;
    result.beam_modulus = modulus;
    result.radius_ratio = radius_ratio;
    result.strength = strength;
    result.youngs_modulus = {370e9, 1e9};
    result.packings = {{7, {}}};
    return cdem::config::material_toml(
        {"test", "cdem calibrate x.toml -o m.toml", "m.h5", 1.0, &settings, &result});
}

class MaterialFile : public ::testing::Test {
  protected:
    std::filesystem::path write(const std::string& name, const std::string& text) {
        const auto p = folder_.path() / name;
        std::filesystem::create_directories(p.parent_path());
        std::ofstream(p) << text;
        return p;
    }
    cdem::test::TemporaryFolder folder_{"cdem_test_material"};
};

TEST_F(MaterialFile, ItsValuesReadBackBitForBitRelativeToTheConfig) {
    const double modulus = 4.7274163819e14 / 3.0, ratio = 0.7193010407, strength = 6.9246e8 / 7.0;
    write("materials/alumina.toml", material_text(modulus, ratio, strength));
    const auto config = write("cases/run.toml", "[matrix]\nfile = \"../materials/alumina.toml\"\n");
    const auto s = cdem::config::load_file(config);
    EXPECT_EQ(s.matrix.beam_modulus, modulus);
    EXPECT_EQ(s.matrix.beam_radius_ratio, ratio);
    EXPECT_EQ(s.matrix.strength, strength);
    EXPECT_EQ(s.matrix.density, 3950.0);
    EXPECT_CONTAINS(s.matrix.file, "materials/alumina.toml");
    EXPECT_EQ(s.fibre.beam_modulus, cdem::config::defaults().fibre.beam_modulus);
}

TEST_F(MaterialFile, ExplicitKeysAndSetWinOverTheFile) {
    write("m.toml", material_text(1e14, 0.5, 1e8));
    const auto config = write("run.toml", "[fibre]\nfile = \"m.toml\"\nbeam_radius_ratio = 0.9\n");
    const auto s = cdem::config::load_file(config, {"fibre.strength=5.0"});
    EXPECT_EQ(s.fibre.beam_modulus, 1e14);
    EXPECT_EQ(s.fibre.beam_radius_ratio, 0.9);
    EXPECT_EQ(s.fibre.strength, 5.0);
}

TEST_F(MaterialFile, ProblemsAreNamed) {
    const auto missing = write("a.toml", "[matrix]\nfile = \"nowhere.toml\"\n");
    try {
        cdem::config::load_file(missing);
        FAIL() << "no error";
    } catch (const ConfigError& e) {
        EXPECT_CONTAINS(e.what(), "matrix.file");
        EXPECT_CONTAINS(e.what(), "nowhere.toml");
        EXPECT_CONTAINS(e.what(), "cannot open the material file");
    }
    write("no_table.toml", "density = 1.0\n");
    const auto no_table = write("b.toml", "[matrix]\nfile = \"no_table.toml\"\n");
    try {
        cdem::config::load_file(no_table);
        FAIL() << "no error";
    } catch (const ConfigError& e) {
        EXPECT_CONTAINS(e.what(), "no_table.toml: a material file needs a [material] table");
    }
    write("bad_key.toml", "[material]\ndensty = 1.0\n");
    const auto bad_key = write("c.toml", "[matrix]\nfile = \"bad_key.toml\"\n");
    try {
        cdem::config::load_file(bad_key);
        FAIL() << "no error";
    } catch (const ConfigError& e) {
        EXPECT_CONTAINS(e.what(), "bad_key.toml:2:1: unknown key 'matrix.densty'");
        EXPECT_CONTAINS(e.what(), "did you mean 'matrix.density'");
    }
}

TEST(Config, ShippedMaterialsAreCalibratedAndLoad) {
    for (const char* material : {"alumina", "aluminium"}) {
        const std::string file =
            std::string(CDEM_SOURCE_DIR) + "/configs/materials/" + material + ".toml";
        const auto s = cdem::config::load_text("[matrix]\nfile = \"" + file + "\"\n", "cfg.toml");
        EXPECT_GT(s.matrix.beam_modulus, 0.0) << material;
        EXPECT_NE(s.matrix.beam_modulus, cdem::config::defaults().matrix.beam_modulus) << material;
    }
}

// --- inputs the fuzzer (tests/fuzz) found; each has its input in tests/fuzz/corpus/config ----

TEST(Config, StringsWithControlCharactersRoundTripThroughTheResolvedToml) {
    const auto s = cdem::config::load_text(
        "[specimen]\nfile = \"a\\nb\\tc\\u0001\\u007f\\\"\\\\\"\n", "cfg.toml");
    EXPECT_EQ(s.specimen.file, "a\nb\tc\x01\x7f\"\\");
    const std::string text = cdem::config::to_toml(s, false);
    const auto back = cdem::config::load_text(text, "resolved.toml");
    EXPECT_EQ(back.specimen.file, s.specimen.file);
    EXPECT_EQ(cdem::config::quote_string("a\nb\x01\x7f"), "\"a\\nb\\u0001\\u007f\"");
}

TEST(Config, LongUnknownKeyIsReportedWithoutQuadraticWork) {
    const std::string key(1 << 16, 'k');
    const auto start = std::chrono::steady_clock::now();
    const auto e = error_of("[solver]\n" + key + " = 1\n");
    const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
    EXPECT_CONTAINS(e, "unknown key 'solver.kkkk");
    EXPECT_EQ(e.find("did you mean"), std::string::npos);
    EXPECT_LT(took.count(), 2.0); // it was minutes under the sanitizers
}

TEST(Config, IntegerBoundsAreExactBeyondTheDoublePrecision) {
    // 9000000000000000001 rounds to the double 9e18, the bound of packing.seed.
    EXPECT_CONTAINS(error_of("[packing]\nseed = 9000000000000000001\n"),
                    "key 'packing.seed' = 9000000000000000001 is out of range; accepted: 0 <= "
                    "value <= 9000000000000000000, integer");
    EXPECT_EQ(
        cdem::config::load_text("[packing]\nseed = 9000000000000000000\n", "cfg.toml").packing.seed,
        9'000'000'000'000'000'000);
    EXPECT_CONTAINS(error_of("", {"fibres.seed=9223372036854775807"}), "is out of range");
    cdem::config::Range open{0.5, 3.0, true, true}; // 0.5 < value < 3
    EXPECT_FALSE(open.contains_integer(0));
    EXPECT_TRUE(open.contains_integer(1));
    EXPECT_TRUE(open.contains_integer(2));
    EXPECT_FALSE(open.contains_integer(3));
}

TEST_F(MaterialFile, AFolderOrAFileThatNeverEndsIsAnError) {
    const auto folder = write("a.toml", "[matrix]\nfile = \".\"\n");
    try {
        cdem::config::load_file(folder);
        FAIL() << "no error";
    } catch (const ConfigError& e) {
        EXPECT_CONTAINS(e.what(), "matrix.file");
        EXPECT_CONTAINS(e.what(), "is a folder, not a material file");
    }
    if (!std::filesystem::exists("/dev/zero"))
        GTEST_SKIP() << "no /dev/zero";
    const auto endless = write("b.toml", "[matrix]\nfile = \"/dev/zero\"\n");
    try {
        cdem::config::load_file(endless);
        FAIL() << "no error";
    } catch (const ConfigError& e) {
        EXPECT_CONTAINS(e.what(), "/dev/zero: longer than 16 MiB: not a material file");
    }
    try {
        cdem::config::load_file("/dev/zero");
        FAIL() << "no error";
    } catch (const ConfigError& e) {
        EXPECT_CONTAINS(e.what(), "/dev/zero: longer than 16 MiB: not a config file");
    }
}

} // namespace
