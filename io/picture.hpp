// The picture a researcher wants first: the final crack pattern over the stress field, drawn by
// cdem itself (`cdem run ... --png crack.png`). Disks are filled by viridis of a per-disk scalar
// (⟨σ_h⟩₊ by default) clipped at a high percentile, fibre disks grey, failed (RDEF) disks in their
// own colour; broken bonds are thick segments between the two centres, matrix cracks and
// interface debonding in different colours; fibre circles and holes outlined; a colour bar with
// ticks, the field's label and a legend on the right (a built-in 5 × 7 bitmap font). Edges are
// anti-aliased by pixel coverage (no supersampling). Deterministic: the same input gives the same
// bytes (for a given zlib).
#pragma once

#include "core/bonds.hpp"
#include "core/geometry.hpp"
#include "core/particles.hpp"
#include "png.hpp"

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>

namespace cdem::io {

struct CrackPictureStyle {
    Rgb background{255, 255, 255};
    Rgb fibre_disk{178, 182, 194};  // neutral grey, slightly blue
    Rgb failed_disk{0, 0, 0};       // a matrix disk failed by RDEF
    Rgb crack{200, 0, 0};           // broken matrix (and fibre) bonds
    Rgb debond{255, 0, 255};        // broken interface bonds
    Rgb no_data{255, 200, 200};     // a disk whose field value is not finite
    Rgb fibre_outline{60, 60, 60};  // fibre circles
    Rgb hole_outline{0, 0, 0};      // holes
    Rgb box_outline{190, 190, 190}; // the bounding box
    Rgb tool{215, 215, 215};        // rigid tools (rollers, indenter), filled
    Rgb tool_outline{60, 60, 60};
    Rgb crack_path{255, 140, 0}; // the main crack's polyline
    Rgb text{0, 0, 0};
};

// What to draw. The spans are views: the arrays must outlive the call. Sizes: x, y, radius and
// field have one entry per disk; phase and failed are per disk or empty (all matrix, none
// failed); bond_i, bond_j, bond_family and bond_state one entry per bond (intact bonds are not
// drawn). Coordinates in metres, y up.
struct CrackPicture {
    std::span<const double> x, y, radius;
    std::span<const Phase> phase;
    std::span<const double> field;        // e.g. ⟨σ_h⟩₊ [Pa]
    std::string field_label = "<σ_h>+";   // '_' makes the next character a subscript
    std::string field_unit = "Pa";        // "Pa" is shown with the SI prefix that suits the range
    std::span<const std::uint8_t> failed; // nonzero: the disk failed (drawn failed whatever phase)
    std::span<const std::int32_t> bond_i, bond_j;
    std::span<const BondFamily> bond_family;
    std::span<const BondState> bond_state;
    std::span<const Circle> fibres, holes;  // outlined
    std::span<const Circle> tools;          // rigid disk tools, filled (they may overhang the box)
    std::span<const double> path_x, path_y; // the main crack's polyline [m] (empty: none)
    Box box;                                // the region drawn [m]
    int width = 1600; // image width [px], colour-bar panel included; the height follows the box
    double clip_percentile = 99.0;   // top of the colour scale: this percentile of the matrix disks
    std::optional<double> field_max; // or this value (field units), e.g. shared by a series
    CrackPictureStyle style;
};

// The rendered raster and how it maps the specimen.
struct CrackPictureImage {
    RgbImage image;
    double scale = 0.0;                    // pixels per metre
    double origin_x = 0.0, origin_y = 0.0; // pixel coordinates of (box.xmin, box.ymax)
    double box_xmin = 0.0, box_ymax = 0.0;
    double field_min = 0.0, field_max = 0.0; // the colour scale [field units]
    double field_peak = 0.0;  // largest finite value over the mapped disks (> field_max: clipped)
    double crack_width = 0.0; // [px]
    // Continuous pixel coordinates of a point (pixel (i, j) covers [i, i + 1) × [j, j + 1)).
    [[nodiscard]] std::array<double, 2> to_pixel(double x, double y) const {
        return {origin_x + (x - box_xmin) * scale, origin_y + (box_ymax - y) * scale};
    }
};

// Throws std::invalid_argument for inconsistent sizes, a bond id out of range, an empty box, a
// clip_percentile outside [0, 100], a non-finite field_max, a width below 200 px or a picture
// above 100 megapixels.
CrackPictureImage render_crack_picture(const CrackPicture& picture);
// render_crack_picture, then write_png (atomic; std::runtime_error naming the path on failure).
void write_crack_picture(const std::filesystem::path& path, const CrackPicture& picture);

// Views of the stores (phase, bonds) with the given field and box; the stores and the field must
// outlive the picture. Fibres, holes and failed flags are left empty.
CrackPicture crack_picture_of(const Particles& p, const Bonds& b, std::span<const double> field,
                              const Box& box);

// Matplotlib's viridis, 256 entries: entry round(255 t) of t clamped to [0, 1] (NaN gives 0).
Rgb viridis(double t);

// The value a colour scale would take from a sample: linear interpolation between order
// statistics (numpy's default) of the finite values; NaN if there are none. p in [0, 100].
double percentile(std::span<const double> values, double p);

} // namespace cdem::io
