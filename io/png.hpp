// A minimal PNG writer: 8-bit RGB (colour type 2), non-interlaced, one filter chosen per row by
// the minimum sum of absolute differences (libpng's heuristic), the filtered rows compressed by
// zlib's compress2 and split over IDAT chunks, CRCs by zlib's crc32. No ancillary chunk: the bytes
// depend only on the pixels and the zlib build (deterministic for a given zlib).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace cdem::io {

struct Rgb {
    std::uint8_t r = 0, g = 0, b = 0;
    friend bool operator==(const Rgb&, const Rgb&) = default;
};

// An 8-bit RGB raster, rows top to bottom, 3 bytes per pixel.
struct RgbImage {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgb; // [height][width][3]

    RgbImage() = default;
    RgbImage(int w, int h, Rgb fill = {});
    [[nodiscard]] Rgb at(int x, int y) const {
        const std::size_t k = 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                                   static_cast<std::size_t>(x));
        return {rgb[k], rgb[k + 1], rgb[k + 2]};
    }
    void set(int x, int y, Rgb c) {
        const std::size_t k = 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                                   static_cast<std::size_t>(x));
        rgb[k] = c.r, rgb[k + 1] = c.g, rgb[k + 2] = c.b;
    }
};

// The PNG file's bytes. Throws std::invalid_argument for an empty image, a size beyond PNG's
// 2³¹ − 1 or a pixel buffer of the wrong length; std::runtime_error if zlib fails.
std::vector<std::uint8_t> encode_png(const RgbImage& image);

// Writes encode_png(image) to PATH.partial, then renames it to PATH, so a failed write never
// leaves a file under the final name. Throws std::runtime_error naming the path (and the system's
// reason) on failure, after removing the temporary.
void write_png(const std::filesystem::path& path, const RgbImage& image);

// Writes `bytes` to PATH.partial and renames it to PATH (the atomic write of write_png).
void write_file_atomically(const std::filesystem::path& path,
                           const std::vector<std::uint8_t>& bytes);

} // namespace cdem::io
