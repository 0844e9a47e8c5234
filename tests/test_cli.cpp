// The `cdem` command as a user meets it: help on every command, exit status 2 and a clear message
// for bad input with nothing left behind, JSON outputs, and files other tools open.
#include "config/keys.hpp"
#include "config/load.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>

namespace {

namespace fs = std::filesystem;

struct Outcome {
    int status;
    std::string output; // stdout and stderr
};

Outcome run(const std::string& arguments) {
    const std::string command = std::string(CDEM_BINARY) + " " + arguments + " 2>&1";
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe)
        return {-1, "popen failed"};
    std::string output;
    char buffer[4096];
    while (const std::size_t n = fread(buffer, 1, sizeof buffer, pipe))
        output.append(buffer, n);
    const int status = pclose(pipe);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

class Cli : public ::testing::Test {
  protected:
    fs::path file(const std::string& name, const std::string& text) {
        const fs::path p = dir_ / name;
        std::ofstream(p) << text;
        return p;
    }
    cdem::test::TemporaryFolder folder_{"cdem_test_cli"};
    const fs::path& dir_ = folder_.path();
};

const std::string small = " --set specimen.columns=8 --set specimen.rows=5 --set loading.steps=500"
                          " --set loading.relax_steps=500";

TEST_F(Cli, HelpOnEveryCommand) {
    const auto top = run("--help");
    EXPECT_EQ(top.status, 0);
    for (const char* sub : {"run", "pack", "calibrate", "validate", "config"}) {
        EXPECT_CONTAINS(top.output, sub);
        const auto help = run(std::string(sub) + " --help");
        EXPECT_EQ(help.status, 0) << sub;
        EXPECT_CONTAINS(help.output, "Usage");
    }
}

TEST_F(Cli, NoOrUnknownSubcommandIsExitTwo) {
    EXPECT_EQ(run("").status, 2);
    EXPECT_EQ(run("frobnicate").status, 2);
}

TEST_F(Cli, BadConfigIsExitTwoWithFileLineAndNoOutputLeft) {
    const auto cfg = file("bad.toml", "[solver]\nlocal_damping = 1.5\n");
    const fs::path out = dir_ / "out.h5";
    const auto r = run("run " + cfg.string() + " -o " + out.string());
    EXPECT_EQ(r.status, 2);
    EXPECT_CONTAINS(r.output,
                    cfg.string() + ":2:17: key 'solver.local_damping' = 1.5 is out of range");
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(out.string() + ".partial"));
    EXPECT_FALSE(fs::exists(dir_ / "out.xdmf"));
}

TEST_F(Cli, TomlSyntaxErrorIsExitTwo) {
    const auto cfg = file("syntax.toml", "[solver\nlocal_damping = 0.5\n");
    const auto r = run("run " + cfg.string() + " -o " + (dir_ / "out.h5").string());
    EXPECT_EQ(r.status, 2);
    EXPECT_CONTAINS(r.output, cfg.string() + ":1:");
    EXPECT_CONTAINS(r.output, "TOML syntax error");
}

TEST_F(Cli, MissingConfigAndMissingOutputFolderAreExitTwo) {
    EXPECT_EQ(run("run " + (dir_ / "none.toml").string() + " -o x.h5").status, 2);
    const auto cfg = file("ok.toml", "");
    const auto r = run("run " + cfg.string() + " -o " + (dir_ / "no" / "out.h5").string() + small);
    EXPECT_EQ(r.status, 2);
    EXPECT_CONTAINS(r.output, "does not exist");
}

TEST_F(Cli, BadSetIsExitTwo) {
    const auto cfg = file("ok.toml", "");
    const auto r =
        run("run " + cfg.string() + " -o " + (dir_ / "o.h5").string() + " --set loading.stepz=3");
    EXPECT_EQ(r.status, 2);
    EXPECT_CONTAINS(
        r.output,
        "--set loading.stepz=3: unknown key 'loading.stepz' (did you mean 'loading.steps'?)");
}

TEST_F(Cli, RunWritesTheFileAndPrintsJson) {
    const auto cfg = file("ok.toml", "[solver]\nlocal_damping = 0.7\n");
    const fs::path out = dir_ / "run.h5";
    const auto r = run("run " + cfg.string() + " -o " + out.string() + small + " --json");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_CONTAINS(r.output, "\"youngs_modulus\": ");
    EXPECT_CONTAINS(r.output, "\"poisson_ratio\": ");
    EXPECT_CONTAINS(r.output, "\"relaxed\": ");
    EXPECT_TRUE(fs::exists(out));
    EXPECT_TRUE(fs::exists(dir_ / "run.xdmf"));
    if (fs::exists("/usr/bin/h5dump")) {
        const int status =
            std::system(("/usr/bin/h5dump -H " + out.string() + " >/dev/null").c_str());
        EXPECT_EQ(status, 0) << "h5dump cannot read the run file";
    }
}

const std::string small_calibration = " --set packing.disks=300 --set calibration.packings=2"
                                      " --set calibration.sweep_points=5";

TEST_F(Cli, CalibrateWritesAMaterialFileRunsLoadAndItsCurves) {
    const auto cfg =
        file("cal.toml", "[specimen]\nkind = \"packing\"\n[loading]\nsolver = \"static\"\n");
    const fs::path material = dir_ / "m.toml";
    const auto r = run("calibrate " + cfg.string() + " -o " + material.string() +
                       small_calibration + " --json");
    ASSERT_EQ(r.status, 0) << r.output;
    for (const char* key : {"\"beam_modulus\": ", "\"beam_radius_ratio\": ", "\"strength\": ",
                            "\"achieved\": {\"youngs_modulus\": {\"mean\": ", "\"packings\": 2"})
        EXPECT_CONTAINS(r.output, key);
    EXPECT_TRUE(fs::exists(dir_ / "m.h5"));
    // A run loads the material file.
    const auto use = file("use.toml", "[matrix]\nfile = \"m.toml\"\n");
    const auto check = run("config --check " + use.string());
    ASSERT_EQ(check.status, 0) << check.output;
    EXPECT_CONTAINS(check.output, "m.toml");
    // Same settings, same bytes.
    const fs::path again = dir_ / "again.toml";
    ASSERT_EQ(run("calibrate " + cfg.string() + " -o " + again.string() + " --curves " +
                  (dir_ / "m.h5").string() + " --name m" + small_calibration + " -q")
                  .status,
              0);
    std::ifstream a(material), b(again);
    std::string ta((std::istreambuf_iterator<char>(a)), {}),
        tb((std::istreambuf_iterator<char>(b)), {});
    EXPECT_EQ(ta.substr(ta.find("\n[material]")), tb.substr(tb.find("\n[material]")));
}

TEST_F(Cli, CalibrateBadInputIsExitTwoAndAnUnreachableTargetIsExitOneWithCurvesKept) {
    const auto cfg =
        file("cal.toml", "[specimen]\nkind = \"packing\"\n[loading]\nsolver = \"static\"\n");
    const auto bad =
        run("calibrate " + cfg.string() + " -o " + (dir_ / "m.toml").string() +
            " --set calibration.radius_ratio_min=1.5 --set calibration.radius_ratio_max=1.0");
    EXPECT_EQ(bad.status, 2);
    EXPECT_CONTAINS(bad.output, "calibration.radius_ratio_min = 1.5 must be below");
    const auto unreachable = run("calibrate " + cfg.string() + " -o " + (dir_ / "u.toml").string() +
                                 small_calibration + " --set calibration.poisson_ratio=0.95 -q");
    EXPECT_EQ(unreachable.status, 1);
    EXPECT_CONTAINS(unreachable.output, "outside the swept range");
    EXPECT_FALSE(fs::exists(dir_ / "u.toml"));
    EXPECT_TRUE(fs::exists(dir_ / "u.h5"));
}

TEST_F(Cli, ValidateJsonListsEveryCase) {
    // The costly cases (packing, calibration, kirsch) have their own tests.
    const auto r = run("validate cantilever two_disk_energy --json");
    EXPECT_EQ(r.status, 0) << r.output;
    const auto list = run("validate --list");
    for (const char* name :
         {"cantilever", "two_disk_energy", "packing", "volume_average", "calibration", "kirsch"})
        EXPECT_CONTAINS(list.output, name);
    for (const char* name : {"cantilever", "two_disk_energy"})
        EXPECT_CONTAINS(r.output, std::string("\"name\": \"") + name + "\"");
    EXPECT_CONTAINS(r.output, "\"pass\": true");
    EXPECT_EQ(r.output.find("\"pass\": false"), std::string::npos);
    EXPECT_EQ(run("validate no_such_case").status, 2);
}

// A slowdown below one would load the explicit reference faster than the case, not closer to
// the quasi-static limit: refused before any run, naming the option, the value and the range.
TEST_F(Cli, ExplicitSlowdownBelowOneIsExitTwo) {
    const auto r = run("validate quasi_static_agreement --explicit-slowdown 0.5");
    EXPECT_EQ(r.status, 2);
    EXPECT_CONTAINS(r.output, "--explicit-slowdown: Value 0.5 not in range 1");
}

TEST_F(Cli, ConfigDefaultsIsAValidConfigWithEveryKey) {
    const auto r = run("config --defaults");
    ASSERT_EQ(r.status, 0);
    const auto back = cdem::config::load_text(r.output, "defaults");
    EXPECT_EQ(cdem::config::to_toml(back, false),
              cdem::config::to_toml(cdem::config::defaults(), false));
    cdem::RunSettings s{};
    for (const auto& key : cdem::config::declare_keys(s)) {
        const std::string leaf = key.path.substr(key.path.find('.') + 1);
        EXPECT_CONTAINS(r.output, leaf + " = ");
    }
}

const std::string small_pack = " --set packing.disks=300 --set packing.growth_rate=0.05";

TEST_F(Cli, PackPrintsTheQualityReportAsJsonWithEveryKey) {
    const auto cfg = file("pack.toml", "[fibres]\narrangement = \"single\"\nradius = 4.0\n");
    const fs::path out = dir_ / "packing.h5";
    const auto r =
        run("pack " + cfg.string() + " -o " + out.string() + small_pack + " --json --seed 3");
    ASSERT_EQ(r.status, 0) << r.output;
    for (const char* key :
         {"n_particles", "compacity", "coordination_mean", "radius_mean", "radius_cov",
          "fabric_anisotropy", "n_rattlers", "max_overlap", "fibre_fraction", "n_fibres", "seed"})
        EXPECT_CONTAINS(r.output, std::string("\"") + key + "\": ");
    EXPECT_CONTAINS(r.output, "\"seed\": 3");
    EXPECT_CONTAINS(r.output, "\"n_fibres\": 1");
    EXPECT_TRUE(fs::exists(out));
    EXPECT_TRUE(fs::exists(dir_ / "packing.xdmf"));
    if (fs::exists("/usr/bin/h5dump")) {
        const int status = std::system(("/usr/bin/h5dump " + out.string() + " >/dev/null").c_str());
        EXPECT_EQ(status, 0) << "h5dump cannot read the packing file";
    }
}

TEST_F(Cli, PackIsDeterministicAndTheSeedChangesIt) {
    const auto cfg = file("pack.toml", "");
    auto bytes = [&](const std::string& name, int seed) {
        const fs::path out = dir_ / name;
        const auto r = run("pack " + cfg.string() + " -o " + out.string() + small_pack +
                           " --seed " + std::to_string(seed));
        EXPECT_EQ(r.status, 0) << r.output;
        std::ifstream in(out, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), {});
    };
    const auto a = bytes("a.h5", 5), b = bytes("b.h5", 5), c = bytes("c.h5", 6);
    EXPECT_FALSE(a.empty());
    EXPECT_EQ(a, b);
    EXPECT_NE(a, c);
}

// Threads inside a run (core/parallel.hpp) change no byte of its output: a failure run of the
// single fibre on a lattice of 4 576 disks, large enough for every threaded stage to split its
// loop, with contacts, interface bonds and RDEF failures (62 disks fail, then the load drops), once
// on one thread and once on two.
TEST_F(Cli, RunWritesTheSameBytesOnAnyThreadCount) {
    const std::string config =
        std::string(CDEM_SOURCE_DIR) + "/configs/cases/single_fibre.toml" +
        " --set specimen.kind=triangular_lattice --set specimen.columns=72" +
        " --set specimen.rows=64 --set specimen.disk_radius=5e-6 --set fibres.radius=14" +
        " --set loading.steps=1500";
    auto bytes = [&](int threads) {
        const fs::path out = dir_ / ("threads_" + std::to_string(threads) + ".h5");
        const auto r = run("run " + config + " -o " + out.string() + " --quiet --threads " +
                           std::to_string(threads));
        EXPECT_EQ(r.status, 0) << r.output;
        std::ifstream in(out, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), {});
    };
    const std::string one = bytes(1), two = bytes(2);
    EXPECT_FALSE(one.empty());
    EXPECT_TRUE(one == two) << "the run file differs between 1 and 2 threads";
}

TEST_F(Cli, RunStartsFromAPackingFile) {
    const auto cfg = file("pack.toml", "");
    const fs::path packing = dir_ / "packing.h5";
    ASSERT_EQ(run("pack " + cfg.string() + " -o " + packing.string() + small_pack).status, 0);
    const auto run_cfg =
        file("run.toml", "[specimen]\nkind = \"file\"\nfile = \"" + packing.string() +
                             "\"\n[loading]\nsteps = 500\n"
                             "relax_steps = 500\n");
    const auto r = run("run " + run_cfg.string() + " -o " + (dir_ / "run.h5").string() + " --json");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_CONTAINS(r.output, "\"disks\": 300");
}

TEST_F(Cli, BadPackingFilesAreExitTwoAndNamed) {
    const auto not_h5 = file("not.h5", "plain text\n");
    const fs::path other = dir_ / "run.h5";
    ASSERT_EQ(run("run " + file("ok.toml", "").string() + " -o " + other.string() + small).status,
              0);
    const std::pair<std::string, std::string> cases[] = {
        {(dir_ / "missing.h5").string(), "no such file"},
        {not_h5.string(), "not an HDF5 file"},
        {other.string(), "schema 'cdem.run', expected 'cdem.packing'"},
    };
    for (const auto& [path, message] : cases) {
        const auto cfg = file("bad.toml", "[specimen]\nkind = \"file\"\nfile = \"" + path + "\"\n");
        const auto r = run("run " + cfg.string() + " -o " + (dir_ / "x.h5").string());
        EXPECT_EQ(r.status, 2) << path;
        EXPECT_CONTAINS(r.output, "specimen.file: " + path + ": " + message);
    }
}

TEST_F(Cli, UnreachableFibreFractionIsExitTwo) {
    const auto cfg = file("f.toml", "[fibres]\narrangement = \"random\"\nradius = 4.0\n"
                                    "volume_fraction = 0.85\n");
    const auto r = run("pack " + cfg.string() + " -o " + (dir_ / "p.h5").string() + small_pack);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output,
                    cfg.string() + ": impossible request: fibres.arrangement = \"random\"");
    EXPECT_CONTAINS(r.output, "hexagonal close packing");
    EXPECT_FALSE(fs::exists(dir_ / "p.h5"));
}

// Requests no run can meet are refused before any work (core/feasibility.hpp), naming the keys.
TEST_F(Cli, ImpossibleRequestsAreExitTwoBeforeAnyWork) {
    const fs::path out = dir_ / "x.h5";
    const std::string cases = std::string(CDEM_SOURCE_DIR) + "/configs/cases/";
    const std::pair<std::string, std::string> requests[] = {
        {cases + "plate_with_hole.toml --set hole.radius_ratio=0.49",
         "impossible request: hole.radius_ratio = 0.49"},
        {cases + "single_fibre.toml --set packing.target_compacity=0.9",
         "impossible request: packing.target_compacity = 0.9"},
        {cases + "single_fibre.toml --set fibres.radius=200", "one fibre does not fit the box"},
        {cases + "single_fibre.toml --set fibres.radius=2", "key 'fibres.radius' = 2"},
        {std::string(CDEM_SOURCE_DIR) + "/configs/demo/lattice_tension.toml --set "
                                        "specimen.columns=100000 --set specimen.rows=100000",
         "9999950000 disks need about"},
    };
    for (const auto& [arguments, message] : requests) {
        const auto r = run("run " + arguments + " -o " + out.string());
        EXPECT_EQ(r.status, 2) << arguments << "\n" << r.output;
        EXPECT_CONTAINS(r.output, message);
        EXPECT_FALSE(fs::exists(out));
    }
}

TEST_F(Cli, ABoxNarrowerThanADiskIsExitTwoNotAHang) {
    const auto cfg = file("thin.toml", "[packing]\ndisks = 3\naspect_ratio = 100.0\n");
    const auto r = run("pack " + cfg.string() + " -o " + (dir_ / "p.h5").string());
    EXPECT_EQ(r.status, 2);
    EXPECT_CONTAINS(r.output, "narrower than a disk");
}

} // namespace
