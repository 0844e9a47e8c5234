// Configuration (config/): every kind of bad input gets a message naming where (file, line and
// column, or the --set argument), the key, the value and what is accepted.
#include "config/keys.hpp"
#include "config/load.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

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
    s.material.beam_modulus = 1.0 / 3.0 * 1e12;
    const auto back = cdem::config::load_text(cdem::config::to_toml(s, false), "x.toml");
    EXPECT_EQ(back.solver.damping.local, s.solver.damping.local);
    EXPECT_EQ(back.material.beam_modulus, s.material.beam_modulus);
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
            EXPECT_TRUE(key.range.contains(static_cast<double>(*i))) << key.path;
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
    const auto s = cdem::config::load_text("[material]\nbeam_modulus = 2\n", "cfg.toml");
    EXPECT_EQ(s.material.beam_modulus, 2.0);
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
    EXPECT_CONTAINS(
        error_of("[material]\nbeam_modulus = -1e9\n"),
        "key 'material.beam_modulus' = -1e+09 Pa is out of range; accepted: 0.0 < value");
    EXPECT_CONTAINS(error_of("[material]\nbeam_modulus = 0\n"), "out of range");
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

TEST(Config, ShippedDemoConfigLoads) {
    EXPECT_NO_THROW(cdem::config::load_file(std::string(CDEM_SOURCE_DIR) +
                                            "/configs/demo/lattice_tension.toml"));
}

} // namespace
