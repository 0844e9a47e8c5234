// The packing file (io/packing_file.cpp): what `cdem pack` writes reads back exactly, and every
// broken file is refused with a message that names it and says what is wrong.
#include "config/keys.hpp"
#include "core/specimen.hpp"
#include "io/h5.hpp"
#include "io/layout.hpp"
#include "io/packing_file.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace {

namespace fs = std::filesystem;

class PackingFile : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        auto s = cdem::config::defaults();
        s.specimen.kind = "packing";
        s.packing.disks = 400;
        s.packing.growth_rate = 0.05;
        s.fibres.arrangement = "single";
        s.fibres.radius = 3.0;
        settings_ = new cdem::RunSettings(s);
        specimen_ = new cdem::Specimen(cdem::build_specimen(s));
    }
    static void TearDownTestSuite() {
        delete settings_;
        delete specimen_;
    }

    fs::path write(const std::string& name) {
        const fs::path p = dir_ / name;
        cdem::io::write_packing_file(p, cdem::config::to_toml(*settings_, false), *specimen_,
                                     cdem::specimen_quality(*specimen_), 1, 1);
        return p;
    }
    std::string error_of(const fs::path& p) {
        try {
            cdem::io::read_packing_file(p, 3950.0, 1.0);
        } catch (const cdem::io::FileError& e) {
            return e.what();
        }
        return "";
    }

    static cdem::RunSettings* settings_;
    static cdem::Specimen* specimen_;
    cdem::test::TemporaryFolder folder_{"cdem_test_packing_file"};
    const fs::path& dir_ = folder_.path();
};
cdem::RunSettings* PackingFile::settings_ = nullptr;
cdem::Specimen* PackingFile::specimen_ = nullptr;

TEST_F(PackingFile, RoundTripIsExact) {
    const auto loaded = cdem::io::read_packing_file(write("p.h5"), 3950.0, 1.0);
    const auto& p = specimen_->particles;
    EXPECT_EQ(loaded.particles.x, p.x);
    EXPECT_EQ(loaded.particles.y, p.y);
    EXPECT_EQ(loaded.particles.radius, p.radius);
    EXPECT_EQ(loaded.particles.phase, p.phase);
    // The file stores no masses: a specimen made from it takes each phase's density again.
    const auto again =
        cdem::specimen_from_disks(loaded.particles, specimen_->box, loaded.pairs, *settings_);
    EXPECT_EQ(again.particles.mass, p.mass);
    EXPECT_EQ(again.particles.inertia, p.inertia);
    EXPECT_EQ(again.bonds.beam.modulus, specimen_->bonds.beam.modulus); // interface beams included
    ASSERT_EQ(loaded.pairs.size(), specimen_->bonds.size());
    for (std::size_t k = 0; k < loaded.pairs.size(); ++k) {
        EXPECT_EQ(loaded.pairs[k].first, specimen_->bonds.i[k]);
        EXPECT_EQ(loaded.pairs[k].second, specimen_->bonds.j[k]);
    }
    EXPECT_EQ(loaded.width, specimen_->box.width());
    EXPECT_EQ(loaded.height, specimen_->box.height());
}

TEST_F(PackingFile, ASpecimenFromTheFileHasTheSameBeams) {
    const auto loaded = cdem::io::read_packing_file(write("p.h5"), 3950.0, 1.0);
    const auto again = cdem::specimen_from_disks(
        loaded.particles, {0, 0, loaded.width, loaded.height}, loaded.pairs, *settings_);
    EXPECT_EQ(again.bonds.length0, specimen_->bonds.length0);
    EXPECT_EQ(again.bonds.family, specimen_->bonds.family);
    EXPECT_EQ(again.bonds.beam.area, specimen_->bonds.beam.area);
    EXPECT_EQ(again.bonds.axial_stiffness, specimen_->bonds.axial_stiffness);
    EXPECT_EQ(again.bonds.bending_stiffness, specimen_->bonds.bending_stiffness);
}

TEST_F(PackingFile, TruncatedFileIsRefused) {
    const auto p = write("p.h5");
    fs::resize_file(p, fs::file_size(p) / 2);
    const auto e = error_of(p);
    EXPECT_NE(e.find(p.string()), std::string::npos) << e;
    EXPECT_FALSE(e.empty());
}

// Flipped bytes inside the positions: HDF5 keeps no check of raw data by default; the datasets'
// Fletcher-32 checksums make the read fail instead of returning damaged coordinates.
TEST_F(PackingFile, CorruptedPositionsAreRefused) {
    const auto p = write("p.h5");
    haddr_t address = 0;
    hsize_t size = 0;
    {
        const auto file = cdem::h5::open_file_read(p.string());
        const cdem::h5::Handle set(
            H5Dopen2(file.id(), "/particles/all/position/value", H5P_DEFAULT), H5Dclose, "open");
        unsigned mask = 0;
        const hsize_t origin[3] = {0, 0, 0};
        ASSERT_GE(H5Dget_chunk_info_by_coord(set.id(), origin, &mask, &address, &size), 0);
    }
    ASSERT_GT(size, 64u);
    {
        std::fstream f(p, std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(static_cast<std::streamoff>(address + size / 2));
        const std::string junk(16, '\x5a');
        f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
    }
    const auto e = error_of(p);
    EXPECT_EQ(e, p.string() + ": dataset /particles/all/position/value cannot be read: checksum or "
                              "structure damaged (corrupted file?)");
}

TEST_F(PackingFile, NotHdf5MissingAndWrongSchemaAreNamed) {
    const fs::path text = dir_ / "text.h5";
    std::ofstream(text) << "not HDF5\n";
    EXPECT_EQ(error_of(text), text.string() + ": not an HDF5 file");
    EXPECT_EQ(error_of(dir_ / "none.h5"), (dir_ / "none.h5").string() + ": no such file");
    const auto p = write("p.h5");
    {
        const auto file = cdem::h5::Handle(H5Fopen(p.string().c_str(), H5F_ACC_RDWR, H5P_DEFAULT),
                                           H5Fclose, "open");
        H5Adelete(file.id(), cdem::layout::schema_version_attribute);
        cdem::h5::attribute(file.id(), cdem::layout::schema_version_attribute, std::int64_t{99});
    }
    EXPECT_NE(error_of(p).find("schema version 99, this cdem reads 1"), std::string::npos)
        << error_of(p);
}

TEST_F(PackingFile, MissingDatasetIsNamed) {
    const auto p = write("p.h5");
    {
        const auto file = cdem::h5::Handle(H5Fopen(p.string().c_str(), H5F_ACC_RDWR, H5P_DEFAULT),
                                           H5Fclose, "open");
        H5Ldelete(file.id(), "/bonds/pairs", H5P_DEFAULT);
    }
    EXPECT_EQ(error_of(p),
              p.string() + ": missing dataset /bonds/pairs (is this a cdem packing file?)");
}

} // namespace
