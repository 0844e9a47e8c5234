#include "png.hpp"

#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <system_error>

namespace cdem::io {

RgbImage::RgbImage(int w, int h, Rgb fill) : width(w), height(h) {
    if (w < 0 || h < 0)
        throw std::invalid_argument("RgbImage: negative size");
    rgb.resize(3 * static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
    for (std::size_t k = 0; k < rgb.size(); k += 3)
        rgb[k] = fill.r, rgb[k + 1] = fill.g, rgb[k + 2] = fill.b;
}

namespace {

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
    out.push_back(static_cast<std::uint8_t>(v >> 24));
    out.push_back(static_cast<std::uint8_t>(v >> 16));
    out.push_back(static_cast<std::uint8_t>(v >> 8));
    out.push_back(static_cast<std::uint8_t>(v));
}

// length, type, data, CRC-32 of type and data (PNG spec §5.3).
void put_chunk(std::vector<std::uint8_t>& out, const char (&type)[5], const std::uint8_t* data,
               std::size_t size) {
    put_u32(out, static_cast<std::uint32_t>(size));
    const std::size_t start = out.size();
    out.insert(out.end(), type, type + 4);
    out.insert(out.end(), data, data + size);
    uLong crc = crc32(0L, Z_NULL, 0);
    // crc32 takes a uInt length: chunks here are far below 4 GiB (IDAT is split).
    crc = crc32(crc, out.data() + start, static_cast<uInt>(4 + size));
    put_u32(out, static_cast<std::uint32_t>(crc));
}

std::uint8_t paeth(int a, int b, int c) {
    const int p = a + b - c;
    const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
    if (pa <= pb && pa <= pc)
        return static_cast<std::uint8_t>(a);
    return static_cast<std::uint8_t>(pb <= pc ? b : c);
}

// Filters one row (PNG spec §9) with each of the five filters and keeps the one of least
// Σ |signed byte| — the heuristic of libpng; ties go to the lower filter type, so the choice is
// deterministic. `prev` is the previous raw row (zeros for the first).
void filter_row(const std::uint8_t* row, const std::uint8_t* prev, std::size_t n,
                std::vector<std::uint8_t>& candidate, std::uint8_t* out) {
    constexpr std::size_t bpp = 3;
    std::uint8_t* v = candidate.data();
    std::uint64_t best_cost = std::numeric_limits<std::uint64_t>::max();
    auto keep = [&](int type) {
        std::uint64_t cost = 0;
        for (std::size_t k = 0; k < n; ++k)
            cost += v[k] < 128 ? v[k] : 256 - v[k];
        if (cost < best_cost) {
            best_cost = cost;
            out[0] = static_cast<std::uint8_t>(type);
            std::memcpy(out + 1, v, n);
        }
    };
    auto left = [&](std::size_t k) { return k >= bpp ? int{row[k - bpp]} : 0; };
    auto upper_left = [&](std::size_t k) { return k >= bpp ? int{prev[k - bpp]} : 0; };
    std::memcpy(v, row, n); // 0: none
    keep(0);
    for (std::size_t k = 0; k < n; ++k) // 1: sub
        v[k] = static_cast<std::uint8_t>(row[k] - left(k));
    keep(1);
    for (std::size_t k = 0; k < n; ++k) // 2: up
        v[k] = static_cast<std::uint8_t>(row[k] - prev[k]);
    keep(2);
    for (std::size_t k = 0; k < n; ++k) // 3: average
        v[k] = static_cast<std::uint8_t>(row[k] - (left(k) + int{prev[k]}) / 2);
    keep(3);
    for (std::size_t k = 0; k < n; ++k) // 4: Paeth
        v[k] = static_cast<std::uint8_t>(row[k] - paeth(left(k), prev[k], upper_left(k)));
    keep(4);
}

} // namespace

std::vector<std::uint8_t> encode_png(const RgbImage& image) {
    constexpr auto max_side = static_cast<long long>(std::numeric_limits<std::int32_t>::max());
    if (image.width <= 0 || image.height <= 0 || image.width > max_side || image.height > max_side)
        throw std::invalid_argument("encode_png: image size " + std::to_string(image.width) +
                                    " x " + std::to_string(image.height) +
                                    " (each side must be 1 to 2^31 - 1 pixels)");
    const std::size_t w = static_cast<std::size_t>(image.width);
    const std::size_t h = static_cast<std::size_t>(image.height);
    const std::size_t row_bytes = 3 * w;
    if (image.rgb.size() != row_bytes * h)
        throw std::invalid_argument("encode_png: pixel buffer holds " +
                                    std::to_string(image.rgb.size()) + " bytes, expected " +
                                    std::to_string(row_bytes * h));

    // Filtered scanlines: one filter-type byte, then the row.
    std::vector<std::uint8_t> raw((1 + row_bytes) * h);
    std::vector<std::uint8_t> zeros(row_bytes, 0), candidate(row_bytes);
    for (std::size_t y = 0; y < h; ++y) {
        const std::uint8_t* row = image.rgb.data() + y * row_bytes;
        const std::uint8_t* prev = y == 0 ? zeros.data() : row - row_bytes;
        filter_row(row, prev, row_bytes, candidate, raw.data() + y * (1 + row_bytes));
    }

    uLongf packed_size = compressBound(static_cast<uLong>(raw.size()));
    std::vector<std::uint8_t> packed(packed_size);
    const int status =
        compress2(packed.data(), &packed_size, raw.data(), static_cast<uLong>(raw.size()), 6);
    if (status != Z_OK)
        throw std::runtime_error("encode_png: zlib compress2 failed (status " +
                                 std::to_string(status) + ")");
    packed.resize(packed_size);

    std::vector<std::uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    out.reserve(out.size() + packed.size() + 64 + 12 * (packed.size() / (1u << 20)));
    std::vector<std::uint8_t> ihdr;
    put_u32(ihdr, static_cast<std::uint32_t>(w));
    put_u32(ihdr, static_cast<std::uint32_t>(h));
    ihdr.push_back(8); // bit depth
    ihdr.push_back(2); // colour type: RGB
    ihdr.push_back(0); // compression: deflate
    ihdr.push_back(0); // filter method: adaptive, five types
    ihdr.push_back(0); // no interlace
    put_chunk(out, "IHDR", ihdr.data(), ihdr.size());
    constexpr std::size_t idat_max = std::size_t{1} << 20; // 1 MiB per IDAT
    for (std::size_t k = 0; k < packed.size(); k += idat_max)
        put_chunk(out, "IDAT", packed.data() + k, std::min(idat_max, packed.size() - k));
    put_chunk(out, "IEND", nullptr, 0);
    return out;
}

namespace {

[[noreturn]] void write_failed(const std::filesystem::path& path,
                               const std::filesystem::path& partial, const std::string& what,
                               const std::string& reason) {
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
    std::string message = "cannot write " + path.string() + ": " + what;
    if (!reason.empty())
        message += " (" + reason + ")";
    throw std::runtime_error(message);
}

std::string errno_text(int err) {
    return err != 0 ? std::generic_category().message(err) : std::string();
}

} // namespace

void write_file_atomically(const std::filesystem::path& path,
                           const std::vector<std::uint8_t>& bytes) {
    const std::filesystem::path partial = path.string() + ".partial";
    errno = 0;
    std::FILE* f = std::fopen(partial.c_str(), "wb");
    if (f == nullptr)
        write_failed(path, partial, "cannot create " + partial.string(), errno_text(errno));
    errno = 0;
    const std::size_t written = std::fwrite(bytes.data(), 1, bytes.size(), f);
    const int write_errno = errno;
    const bool flushed = std::fflush(f) == 0;
    const int flush_errno = errno;
    const bool closed = std::fclose(f) == 0;
    const int close_errno = errno;
    if (written != bytes.size())
        write_failed(path, partial, "short write to " + partial.string(), errno_text(write_errno));
    if (!flushed || !closed)
        write_failed(path, partial, "cannot flush " + partial.string(),
                     errno_text(flushed ? close_errno : flush_errno));
    std::error_code ec;
    std::filesystem::rename(partial, path, ec);
    if (ec)
        write_failed(path, partial, "cannot rename " + partial.string() + " to it", ec.message());
}

void write_png(const std::filesystem::path& path, const RgbImage& image) {
    write_file_atomically(path, encode_png(image));
}

} // namespace cdem::io
