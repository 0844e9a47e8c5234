// The PNG writer and the crack picture (io/png.hpp, io/picture.hpp). The PNG is read back by an
// independent reader written here (its own CRC-32 table, all five filter types undone), with only
// the inflate step from zlib; optionally by matplotlib.
#include "io/picture.hpp"
#include "io/png.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <zlib.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using cdem::io::Rgb;
using cdem::io::RgbImage;
using Bytes = std::vector<std::uint8_t>;

// temp/cdem_picture_<test name>, created empty, removed at the end.

Bytes read_bytes(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// CRC-32 of the PNG spec's annex D, independent of zlib's.
std::uint32_t reference_crc(const std::uint8_t* data, std::size_t n) {
    static const auto table = [] {
        std::array<std::uint32_t, 256> t{};
        for (std::uint32_t k = 0; k < 256; ++k) {
            std::uint32_t c = k;
            for (int b = 0; b < 8; ++b)
                c = (c & 1) ? 0xedb88320u ^ (c >> 1) : c >> 1;
            t[k] = c;
        }
        return t;
    }();
    std::uint32_t c = 0xffffffffu;
    for (std::size_t k = 0; k < n; ++k)
        c = table[(c ^ data[k]) & 0xff] ^ (c >> 8);
    return c ^ 0xffffffffu;
}

std::uint32_t be32(const std::uint8_t* p) {
    return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
           std::uint32_t{p[3]};
}

struct Chunk {
    std::string type;
    Bytes data;
};

struct DecodedPng {
    std::vector<Chunk> chunks;
    std::uint32_t width = 0, height = 0;
    Bytes inflated;           // the filtered scanlines
    std::vector<int> filters; // filter type of each row
    RgbImage image;
};

// Checks the structure with gtest assertions as it goes; the caller checks HasFatalFailure.
void decode_png(const Bytes& file, DecodedPng& out) {
    const Bytes signature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    ASSERT_GE(file.size(), signature.size());
    ASSERT_TRUE(std::equal(signature.begin(), signature.end(), file.begin())) << "signature";
    std::size_t at = signature.size();
    while (at < file.size()) {
        ASSERT_LE(at + 12, file.size()) << "truncated chunk header at " << at;
        const std::uint32_t length = be32(&file[at]);
        ASSERT_LE(at + 12 + length, file.size()) << "truncated chunk at " << at;
        Chunk c;
        c.type.assign(reinterpret_cast<const char*>(&file[at + 4]), 4);
        c.data.assign(file.begin() + static_cast<std::ptrdiff_t>(at + 8),
                      file.begin() + static_cast<std::ptrdiff_t>(at + 8 + length));
        const std::uint32_t stored = be32(&file[at + 8 + length]);
        EXPECT_EQ(stored, reference_crc(&file[at + 4], 4 + length)) << "CRC of " << c.type;
        out.chunks.push_back(std::move(c));
        at += 12 + length;
    }
    ASSERT_EQ(at, file.size());
    ASSERT_GE(out.chunks.size(), 3u);
    ASSERT_EQ(out.chunks.front().type, "IHDR");
    ASSERT_EQ(out.chunks.back().type, "IEND");
    EXPECT_TRUE(out.chunks.back().data.empty());
    const Bytes& ihdr = out.chunks.front().data;
    ASSERT_EQ(ihdr.size(), 13u);
    out.width = be32(&ihdr[0]);
    out.height = be32(&ihdr[4]);
    EXPECT_EQ(ihdr[8], 8) << "bit depth";
    EXPECT_EQ(ihdr[9], 2) << "colour type RGB";
    EXPECT_EQ(ihdr[10], 0) << "compression";
    EXPECT_EQ(ihdr[11], 0) << "filter method";
    EXPECT_EQ(ihdr[12], 0) << "interlace";
    // IDAT chunks are consecutive, and only IHDR, IDAT and IEND are written
    Bytes compressed;
    for (std::size_t k = 1; k + 1 < out.chunks.size(); ++k) {
        ASSERT_EQ(out.chunks[k].type, "IDAT");
        compressed.insert(compressed.end(), out.chunks[k].data.begin(), out.chunks[k].data.end());
    }
    const std::size_t row = 1 + 3 * std::size_t{out.width};
    const std::size_t expected = row * out.height;
    out.inflated.resize(expected + 1); // one spare byte: uncompress must not need it
    uLongf size = static_cast<uLongf>(out.inflated.size());
    ASSERT_EQ(uncompress(out.inflated.data(), &size, compressed.data(),
                         static_cast<uLong>(compressed.size())),
              Z_OK);
    ASSERT_EQ(size, expected) << "inflated size = height x (1 + 3 width)";
    out.inflated.resize(expected);
    // undo the filters (PNG spec §9)
    out.image = RgbImage(static_cast<int>(out.width), static_cast<int>(out.height));
    const std::size_t n = 3 * std::size_t{out.width};
    for (std::size_t y = 0; y < out.height; ++y) {
        const std::uint8_t type = out.inflated[y * row];
        ASSERT_LE(type, 4) << "filter type of row " << y;
        out.filters.push_back(type);
        const std::uint8_t* f = &out.inflated[y * row + 1];
        std::uint8_t* cur = &out.image.rgb[y * n];
        const std::uint8_t* prev = y > 0 ? cur - n : nullptr;
        for (std::size_t k = 0; k < n; ++k) {
            const int a = k >= 3 ? cur[k - 3] : 0;
            const int b = prev ? prev[k] : 0;
            const int c = (prev && k >= 3) ? prev[k - 3] : 0;
            int pred = 0;
            if (type == 1)
                pred = a;
            else if (type == 2)
                pred = b;
            else if (type == 3)
                pred = (a + b) / 2;
            else if (type == 4) {
                const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b),
                          pc = std::abs(p - c);
                pred = (pa <= pb && pa <= pc) ? a : (pb <= pc ? b : c);
            }
            cur[k] = static_cast<std::uint8_t>(f[k] + pred);
        }
    }
}

// A test image: a flat band, a gradient band and a band of hashed noise, so that rows prefer
// different filters.
RgbImage pattern(int w, int h) {
    RgbImage im(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            Rgb c;
            if (y % 3 == 0)
                c = {10, 200, 30};
            else if (y % 3 == 1)
                c = {static_cast<std::uint8_t>(3 * x + y), static_cast<std::uint8_t>(x * y),
                     static_cast<std::uint8_t>(255 - x)};
            else {
                std::uint32_t s = static_cast<std::uint32_t>(x) * 73856093u ^
                                  static_cast<std::uint32_t>(y) * 19349663u;
                s ^= s >> 13, s *= 0x5bd1e995u, s ^= s >> 15;
                c = {static_cast<std::uint8_t>(s), static_cast<std::uint8_t>(s >> 8),
                     static_cast<std::uint8_t>(s >> 16)};
            }
            im.set(x, y, c);
        }
    return im;
}

void expect_same_pixels(const RgbImage& a, const RgbImage& b) {
    ASSERT_EQ(a.width, b.width);
    ASSERT_EQ(a.height, b.height);
    std::size_t differ = 0;
    for (std::size_t k = 0; k < a.rgb.size(); ++k)
        differ += a.rgb[k] != b.rgb[k];
    EXPECT_EQ(differ, 0u) << "bytes that differ";
}

TEST(Png, StructureIsValid) {
    const RgbImage im = pattern(37, 11);
    DecodedPng d;
    decode_png(cdem::io::encode_png(im), d);
    ASSERT_FALSE(HasFatalFailure());
    EXPECT_EQ(d.width, 37u);
    EXPECT_EQ(d.height, 11u);
    EXPECT_EQ(d.inflated.size(), 11u * (1 + 3 * 37));
}

TEST(Png, TinyImageRoundTripsPixelExact) {
    RgbImage im(3, 2);
    im.set(0, 0, {255, 0, 0});
    im.set(1, 0, {0, 255, 0});
    im.set(2, 0, {0, 0, 255});
    im.set(0, 1, {0, 0, 0});
    im.set(1, 1, {128, 128, 128});
    im.set(2, 1, {255, 255, 255});
    DecodedPng d;
    decode_png(cdem::io::encode_png(im), d);
    ASSERT_FALSE(HasFatalFailure());
    expect_same_pixels(d.image, im);

    RgbImage one(1, 1, {7, 8, 9});
    DecodedPng d1;
    decode_png(cdem::io::encode_png(one), d1);
    ASSERT_FALSE(HasFatalFailure());
    expect_same_pixels(d1.image, one);
}

TEST(Png, MixedImageRoundTripsThroughSeveralFiltersAndChunks) {
    // 1200 × 1000 with a third of the rows noise: over 1 MiB compressed, so several IDATs
    const RgbImage im = pattern(1200, 1000);
    DecodedPng d;
    decode_png(cdem::io::encode_png(im), d);
    ASSERT_FALSE(HasFatalFailure());
    expect_same_pixels(d.image, im);
    EXPECT_GE(d.chunks.size(), 4u) << "IHDR, at least two IDAT, IEND";
    bool used[5] = {};
    for (const int f : d.filters)
        used[f] = true;
    EXPECT_GE(used[0] + used[1] + used[2] + used[3] + used[4], 2) << "one filter per row, chosen";
}

TEST(Png, RejectsBadImages) {
    EXPECT_THROW(cdem::io::encode_png(RgbImage()), std::invalid_argument);
    RgbImage bad(4, 4);
    bad.rgb.pop_back();
    EXPECT_THROW(cdem::io::encode_png(bad), std::invalid_argument);
}

TEST(Png, WritesAtomicallyAndNamesThePathOnFailure) {
    cdem::test::TemporaryFolder dir{"cdem_picture"};
    const auto path = dir.path() / "a.png";
    cdem::io::write_png(path, pattern(20, 10));
    EXPECT_TRUE(std::filesystem::exists(path));
    EXPECT_FALSE(std::filesystem::exists(path.string() + ".partial"));
    EXPECT_EQ(read_bytes(path), cdem::io::encode_png(pattern(20, 10)));

    const auto missing = dir.path() / "no_such_folder" / "b.png";
    try {
        cdem::io::write_png(missing, pattern(4, 4));
        ADD_FAILURE() << "no exception";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
    }
    // a folder in the way of the final name: the rename fails, the temporary is removed
    const auto blocked = dir.path() / "blocked.png";
    std::filesystem::create_directories(blocked / "inside");
    EXPECT_THROW(cdem::io::write_png(blocked, pattern(4, 4)), std::runtime_error);
    EXPECT_FALSE(std::filesystem::exists(blocked.string() + ".partial"));
}

TEST(Picture, ViridisEndsAndPercentile) {
    EXPECT_EQ(cdem::io::viridis(0.0), (Rgb{0x44, 0x01, 0x54}));
    EXPECT_EQ(cdem::io::viridis(1.0), (Rgb{0xfd, 0xe7, 0x25}));
    EXPECT_EQ(cdem::io::viridis(-3.0), cdem::io::viridis(0.0));
    EXPECT_EQ(cdem::io::viridis(7.0), cdem::io::viridis(1.0));
    EXPECT_EQ(cdem::io::viridis(std::nan("")), cdem::io::viridis(0.0));
    const std::vector<double> v = {3.0, 1.0, std::nan(""), 4.0, 2.0, 0.0};
    EXPECT_DOUBLE_EQ(cdem::io::percentile(v, 50.0), 2.0);
    EXPECT_DOUBLE_EQ(cdem::io::percentile(v, 100.0), 4.0);
    EXPECT_DOUBLE_EQ(cdem::io::percentile(v, 0.0), 0.0);
    EXPECT_DOUBLE_EQ(cdem::io::percentile(v, 90.0), 3.6); // numpy: 3 + 0.6 (4 - 3)
}

// A hand-made configuration in a 12 × 6 mm box:
//   disks 0–5 matrix in a row at y = 1.5 mm, ⟨σ_h⟩₊ = 0, 1, 2, 3, 4, 5 MPa, disk 5 failed;
//   disk 8 matrix at (8, 3) mm, 2.5 MPa; disks 6, 7 fibre at (9, 3), (10, 3) mm in a fibre
//   circle of radius 1.2 mm about (9.5, 3); a hole of radius 1 mm about (3, 4.5);
//   bonds 0–1 matrix intact, 1–2 matrix broken, 6–8 interface broken, 6–7 fibre intact.
struct Scene {
    std::vector<double> x = {1, 2, 3, 4, 5, 6, 9, 10, 8};
    std::vector<double> y = {1.5, 1.5, 1.5, 1.5, 1.5, 1.5, 3, 3, 3};
    std::vector<double> r = std::vector<double>(9, 0.5e-3);
    std::vector<cdem::Phase> phase = {
        cdem::Phase::matrix, cdem::Phase::matrix, cdem::Phase::matrix,
        cdem::Phase::matrix, cdem::Phase::matrix, cdem::Phase::matrix,
        cdem::Phase::fibre,  cdem::Phase::fibre,  cdem::Phase::matrix};
    std::vector<double> field = {0, 1e6, 2e6, 3e6, 4e6, 5e6, 9e6, 9e6, 2.5e6};
    std::vector<std::uint8_t> failed = {0, 0, 0, 0, 0, 1, 0, 0, 0};
    std::vector<std::int32_t> bi = {0, 1, 6, 6}, bj = {1, 2, 8, 7};
    std::vector<cdem::BondFamily> family = {cdem::BondFamily::matrix, cdem::BondFamily::matrix,
                                            cdem::BondFamily::interface, cdem::BondFamily::fibre};
    std::vector<cdem::BondState> state = {cdem::BondState::intact, cdem::BondState::broken,
                                          cdem::BondState::broken, cdem::BondState::intact};
    std::vector<cdem::Circle> fibres = {{9.5e-3, 3e-3, 1.2e-3}};
    std::vector<cdem::Circle> holes = {{3e-3, 4.5e-3, 1e-3}};

    Scene() {
        for (auto& v : x)
            v *= 1e-3;
        for (auto& v : y)
            v *= 1e-3;
    }
    [[nodiscard]] cdem::io::CrackPicture picture() const {
        cdem::io::CrackPicture p;
        p.x = x, p.y = y, p.radius = r, p.phase = phase, p.field = field, p.failed = failed;
        p.bond_i = bi, p.bond_j = bj, p.bond_family = family, p.bond_state = state;
        p.fibres = fibres, p.holes = holes;
        p.box = {0.0, 0.0, 12e-3, 6e-3};
        p.width = 1600;
        return p;
    }
};

Rgb pixel_at(const cdem::io::CrackPictureImage& out, const RgbImage& im, double x_mm, double y_mm) {
    const auto [px, py] = out.to_pixel(x_mm * 1e-3, y_mm * 1e-3);
    return im.at(static_cast<int>(px), static_cast<int>(py));
}

// An outline is 2 px wide at 1600 px (font pixel 2): one of the pixels within 2 rows of the point
// is fully covered.
bool on_vertical_scan(const cdem::io::CrackPictureImage& out, const RgbImage& im, double x_mm,
                      double y_mm, Rgb c) {
    const auto [px, py] = out.to_pixel(x_mm * 1e-3, y_mm * 1e-3);
    for (int dy = -2; dy <= 2; ++dy)
        if (im.at(static_cast<int>(px), static_cast<int>(py) + dy) == c)
            return true;
    return false;
}

void expect_scene_colours(const cdem::io::CrackPictureImage& out, const RgbImage& im,
                          const cdem::io::CrackPictureStyle& st) {
    using cdem::io::viridis;
    const double lo = out.field_min, hi = out.field_max;
    auto mapped = [&](double v) { return viridis((v - lo) / (hi - lo)); };
    EXPECT_EQ(pixel_at(out, im, 1, 1.5), mapped(0.0)) << "disk 0 centre";
    EXPECT_EQ(pixel_at(out, im, 4, 1.5), mapped(3e6)) << "disk 3 centre";
    EXPECT_EQ(pixel_at(out, im, 5, 1.5), viridis(1.0)) << "disk 4 centre, at or above the top";
    EXPECT_EQ(pixel_at(out, im, 8, 3.3), mapped(2.5e6)) << "disk 8, off the debond line";
    EXPECT_EQ(pixel_at(out, im, 6, 1.5), st.failed_disk) << "failed disk 5";
    EXPECT_EQ(pixel_at(out, im, 10, 3), st.fibre_disk) << "fibre disk 7";
    EXPECT_EQ(pixel_at(out, im, 2.5, 1.5), st.crack) << "midpoint of broken matrix bond 1-2";
    EXPECT_EQ(pixel_at(out, im, 8.5, 3), st.debond) << "midpoint of broken interface bond 6-8";
    EXPECT_EQ(pixel_at(out, im, 9.3, 3), st.fibre_disk) << "intact fibre bond 6-7 not drawn";
    EXPECT_EQ(pixel_at(out, im, 1.3, 1.5), mapped(0.0)) << "intact bond 0-1 not drawn";
    EXPECT_TRUE(on_vertical_scan(out, im, 9.5, 4.2, st.fibre_outline)) << "fibre circle, top";
    EXPECT_TRUE(on_vertical_scan(out, im, 3, 5.5, st.hole_outline)) << "hole, top";
    EXPECT_EQ(pixel_at(out, im, 3, 4.5), st.background) << "inside the hole";
    EXPECT_EQ(pixel_at(out, im, 6, 5), st.background) << "no disk";
}

TEST(Picture, SceneHasTheExpectedColours) {
    const Scene s;
    auto pic = s.picture();
    pic.field_max = 4e6;
    const auto out = cdem::io::render_crack_picture(pic);
    EXPECT_EQ(out.image.width, 1600);
    EXPECT_DOUBLE_EQ(out.field_min, 0.0);
    EXPECT_DOUBLE_EQ(out.field_max, 4e6);
    EXPECT_DOUBLE_EQ(out.field_peak, 4e6) << "the failed and the fibre disks are not mapped";
    expect_scene_colours(out, out.image, pic.style);
    // the colour bar's extreme colours are somewhere in the panel, right of the specimen
    const auto [x_right, y_unused] = out.to_pixel(12e-3, 0.0);
    bool top = false, bottom = false;
    for (int yy = 0; yy < out.image.height; ++yy)
        for (int xx = static_cast<int>(x_right) + 2; xx < out.image.width; ++xx) {
            top = top || out.image.at(xx, yy) == cdem::io::viridis(1.0);
            bottom = bottom || out.image.at(xx, yy) == cdem::io::viridis(0.0);
        }
    EXPECT_TRUE(top && bottom) << "colour bar";
}

TEST(Picture, ScaleClipsAtThePercentile) {
    const Scene s;
    const auto out = cdem::io::render_crack_picture(s.picture());
    // mapped disks 0–4 and 8: {0, 1, 2, 2.5, 3, 4} MPa; the 99th percentile is 3 + 0.95 MPa
    EXPECT_DOUBLE_EQ(out.field_min, 0.0);
    EXPECT_NEAR(out.field_max, 3.95e6, 1e-6);
    EXPECT_DOUBLE_EQ(out.field_peak, 4e6);
    expect_scene_colours(out, out.image, s.picture().style);
}

TEST(Picture, WrittenFileDecodesToTheRenderedPixels) {
    cdem::test::TemporaryFolder dir{"cdem_picture"};
    const Scene s;
    const auto pic = s.picture();
    const auto path = dir.path() / "crack.png";
    cdem::io::write_crack_picture(path, pic);
    DecodedPng d;
    decode_png(read_bytes(path), d);
    ASSERT_FALSE(HasFatalFailure());
    const auto out = cdem::io::render_crack_picture(pic);
    expect_same_pixels(d.image, out.image);
    expect_scene_colours(out, d.image, pic.style);
}

TEST(Picture, SameInputGivesTheSameBytes) {
    cdem::test::TemporaryFolder dir{"cdem_picture"};
    const Scene s;
    cdem::io::write_crack_picture(dir.path() / "a.png", s.picture());
    const Scene s2;
    cdem::io::write_crack_picture(dir.path() / "b.png", s2.picture());
    const Bytes a = read_bytes(dir.path() / "a.png");
    EXPECT_FALSE(a.empty());
    EXPECT_EQ(a, read_bytes(dir.path() / "b.png"));
}

TEST(Picture, RejectsInconsistentInput) {
    const Scene s;
    auto pic = s.picture();
    pic.y = std::span<const double>(s.y).first(3);
    EXPECT_THROW(cdem::io::render_crack_picture(pic), std::invalid_argument);
    Scene t;
    t.bj[1] = 9;
    EXPECT_THROW(cdem::io::render_crack_picture(t.picture()), std::invalid_argument);
    pic = s.picture();
    pic.box = {0, 0, 0, 1};
    EXPECT_THROW(cdem::io::render_crack_picture(pic), std::invalid_argument);
    pic = s.picture();
    pic.width = 20;
    EXPECT_THROW(cdem::io::render_crack_picture(pic), std::invalid_argument);
    pic = s.picture();
    pic.clip_percentile = 101.0;
    EXPECT_THROW(cdem::io::render_crack_picture(pic), std::invalid_argument);
}

TEST(Picture, SignedFieldSpansFromTheLowPercentile) {
    Scene s;
    s.field = {-2e6, -1e6, 0, 1e6, 2e6, 3e6, 0, 0, 4e6}; // mapped: disks 0–4 and 8
    auto pic = s.picture();
    pic.field_label = "σ_h";
    pic.clip_percentile = 90.0;
    const auto out = cdem::io::render_crack_picture(pic);
    const std::vector<double> mapped = {-2e6, -1e6, 0, 1e6, 2e6, 4e6};
    EXPECT_DOUBLE_EQ(out.field_min, cdem::io::percentile(mapped, 10.0));
    EXPECT_DOUBLE_EQ(out.field_max, cdem::io::percentile(mapped, 90.0));
    EXPECT_LT(out.field_min, 0.0);
    EXPECT_EQ(pixel_at(out, out.image, 1, 1.5), cdem::io::viridis(0.0)) << "below the bottom";
    EXPECT_EQ(pixel_at(out, out.image, 8, 3.3), cdem::io::viridis(1.0)) << "above the top";
}

// matplotlib (Debian's python3) reads the file and sees the same pixels; skipped without it.
TEST(Picture, MatplotlibReadsTheFile) {
    const char* python = "/usr/bin/python3";
    if (!std::filesystem::exists(python))
        GTEST_SKIP() << python << " is not installed";
    if (std::system("/usr/bin/python3 -c 'import matplotlib.image' >/dev/null 2>&1") != 0)
        GTEST_SKIP() << "matplotlib is not installed";
    cdem::test::TemporaryFolder dir{"cdem_picture"};
    const Scene s;
    const auto pic = s.picture();
    const auto path = dir.path() / "crack.png";
    cdem::io::write_crack_picture(path, pic);
    const auto out = cdem::io::render_crack_picture(pic);
    const auto [px, py] = out.to_pixel(2.5e-3, 1.5e-3);
    const std::string script = dir.path() / "read.py";
    {
        std::ofstream f(script);
        f << "import sys, matplotlib.image as mi\n"
             "a = mi.imread(sys.argv[1])\n"
             "x, y = int(sys.argv[2]), int(sys.argv[3])\n"
             "print(a.shape[1], a.shape[0], a.shape[2], *[round(float(v) * 255) for v in a[y, "
             "x, :3]])\n";
    }
    const std::string command = std::string(python) + " " + script + " " + path.string() + " " +
                                std::to_string(static_cast<int>(px)) + " " +
                                std::to_string(static_cast<int>(py)) + " 2>&1";
    std::FILE* p = popen(command.c_str(), "r");
    ASSERT_NE(p, nullptr);
    std::string text;
    char buf[256];
    while (std::fgets(buf, sizeof buf, p) != nullptr)
        text += buf;
    ASSERT_EQ(pclose(p), 0) << text;
    std::istringstream in(text);
    int w = 0, h = 0, channels = 0, r = -1, g = -1, b = -1;
    in >> w >> h >> channels >> r >> g >> b;
    EXPECT_EQ(w, out.image.width) << text;
    EXPECT_EQ(h, out.image.height) << text;
    EXPECT_EQ(channels, 3) << text;
    EXPECT_EQ(r, pic.style.crack.r) << text;
    EXPECT_EQ(g, pic.style.crack.g) << text;
    EXPECT_EQ(b, pic.style.crack.b) << text;
}

} // namespace
