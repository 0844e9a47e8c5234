// The run file (io/run_file.cpp, names in io/layout.hpp): what is written reads back, the H5MD
// skeleton is there, a failed write leaves nothing under the final name, and the same run writes
// the same bytes.
#include "config/keys.hpp"
#include "core/uniaxial_tension.hpp"
#include "io/h5.hpp"
#include "io/layout.hpp"
#include "io/run_file.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

namespace {

namespace fs = std::filesystem;

class RunFile : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        auto s = cdem::config::defaults();
        s.specimen.columns = 8;
        s.specimen.rows = 5;
        s.loading.steps = 1000;
        s.loading.relax_steps = 1000;
        settings_ = new cdem::RunSettings(s);
        result_ = new cdem::TensionResult(cdem::run_uniaxial_tension(s));
    }
    static void TearDownTestSuite() {
        delete settings_;
        delete result_;
    }

    fs::path write(const std::string& name) {
        const fs::path p = dir_ / name;
        cdem::io::write_run_file(p, cdem::config::to_toml(*settings_, false), *result_);
        return p;
    }

    static cdem::RunSettings* settings_;
    static cdem::TensionResult* result_;
    cdem::test::TemporaryFolder folder_{"cdem_test_run_file"};
    const fs::path& dir_ = folder_.path();
};
cdem::RunSettings* RunFile::settings_ = nullptr;
cdem::TensionResult* RunFile::result_ = nullptr;

std::string bytes_of(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

TEST_F(RunFile, SchemaConfigCurveAndSummaryReadBack) {
    namespace layout = cdem::layout;
    const auto path = write("run.h5");
    EXPECT_FALSE(fs::exists(path.string() + ".partial"));
    const auto file = cdem::h5::open_file_read(path.string());
    EXPECT_EQ(cdem::h5::read_string_attribute(file.id(), layout::schema_attribute),
              layout::run_schema);
    EXPECT_EQ(cdem::h5::read_int_attribute(file.id(), layout::schema_version_attribute),
              layout::schema_version);

    const cdem::h5::Handle config(H5Gopen2(file.id(), layout::config, H5P_DEFAULT), H5Gclose,
                                  "open");
    EXPECT_EQ(cdem::h5::read_string_attribute(config.id(), layout::config_toml),
              cdem::config::to_toml(*settings_, false));

    const cdem::h5::Handle curve(H5Gopen2(file.id(), layout::curve, H5P_DEFAULT), H5Gclose, "open");
    const auto stress = cdem::h5::read_doubles(curve.id(), "stress");
    ASSERT_EQ(stress.size(), result_->curve.size());
    for (std::size_t k = 0; k < stress.size(); ++k)
        EXPECT_EQ(stress[k], result_->curve[k].stress);

    const cdem::h5::Handle summary(H5Gopen2(file.id(), layout::summary, H5P_DEFAULT), H5Gclose,
                                   "open");
    EXPECT_EQ(cdem::h5::read_double_attribute(summary.id(), "youngs_modulus"),
              result_->youngs_modulus);
    EXPECT_EQ(cdem::h5::read_int_attribute(summary.id(), "disks"), result_->disks);
}

TEST_F(RunFile, ParticlesFollowH5md) {
    namespace layout = cdem::layout;
    const auto path = write("run.h5");
    const auto file = cdem::h5::open_file_read(path.string());
    EXPECT_GT(H5Lexists(file.id(), "/h5md", H5P_DEFAULT), 0);
    EXPECT_GT(H5Aexists_by_name(file.id(), "/h5md", "version", H5P_DEFAULT), 0);
    EXPECT_GT(H5Lexists(file.id(), "/h5md/author", H5P_DEFAULT), 0);
    EXPECT_GT(H5Lexists(file.id(), "/h5md/creator", H5P_DEFAULT), 0);
    const cdem::h5::Handle position(H5Gopen2(file.id(), "/particles/all/position", H5P_DEFAULT),
                                    H5Gclose, "open");
    const auto value = cdem::h5::read_doubles(position.id(), "value");
    const auto& p = result_->final_state.particles;
    ASSERT_EQ(value.size(), 2 * 2 * p.size()); // [frame, particle, xy]
    EXPECT_EQ(value[0], p.x0[0]);
    EXPECT_EQ(value[2 * p.size() + 1], p.y[0]); // frame 1 is the final state
    const auto time = cdem::h5::read_doubles(position.id(), "time");
    ASSERT_EQ(time.size(), 2u);
    EXPECT_EQ(time[1], result_->final_state.time);
    EXPECT_TRUE(fs::exists(cdem::io::xdmf_path(path)));
}

TEST_F(RunFile, TheSameRunWritesTheSameBytes) {
    const auto a = write("a.h5"), b = write("b.h5");
    EXPECT_EQ(bytes_of(a), bytes_of(b));
}

TEST_F(RunFile, AFailedWriteLeavesNoFileBehind) {
    const fs::path target = dir_ / "missing_folder" / "run.h5";
    EXPECT_THROW(cdem::io::write_run_file(target, "", *result_), std::exception);
    EXPECT_FALSE(fs::exists(target));
    EXPECT_FALSE(fs::exists(target.string() + ".partial"));
}

TEST_F(RunFile, OpeningANonHdf5FileIsAClearError) {
    const fs::path p = dir_ / "not.h5";
    std::ofstream(p) << "this is not HDF5\n";
    try {
        cdem::h5::open_file_read(p.string());
        FAIL() << "no error";
    } catch (const cdem::h5::H5Error& e) {
        EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    }
}

} // namespace
