// Voronoi tessellations (MODEL.md §6), both by half-plane clipping, exact and with no coordinate
// snapping (tests compare them with Boost.Polygon's Voronoi builder and with a brute-force
// reference):
// - the radical (power-diagram) Voronoi cells of disks, clipped to a rectangle: the points whose
//   power |x − c_i|² − R_i² is least for disk i. With equal radii they are the ordinary Voronoi
//   cells of the centres. O(N): the candidates of each cell come from a cell list, nearest first,
//   and stop by a security radius (see radical_voronoi). They are the particle volumes of
//   stress.particle_volume = "voronoi" and, with zero radii, the cells of the coarse seeds;
// - the mesoscale Love–Weber stress on the Voronoi cells of coarse seeds, the second tessellation
//   of the scale study: a bond's branch is shared by the length of it that lies in each cell,
//   found by walking the segment from seed to nearer seed.
#pragma once

#include "bonds.hpp"
#include "geometry.hpp"
#include "particles.hpp"

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace cdem {

struct Point2 {
    double x, y;
};

// Convex polygons stored one after another: cell c has the vertices
// vertices[offsets[c], offsets[c + 1]), counter-clockwise.
struct PowerCells {
    std::vector<double> area;          // [cell] [m²]
    std::vector<Point2> vertices;      // empty unless polygons were asked for
    std::vector<std::int64_t> offsets; // [cell + 1]; empty unless polygons were asked for
};

// The radical Voronoi cells of the disks (x[i], y[i], radius[i]) within `region`, one per disk
// in input order. The cell of disk i is the region clipped by the power bisector of each
// candidate j, taken from a cell list in increasing distance d; it stops once no disk left can
// cut it: the bisector of j lies at (d² + R_i² − R_j²)/(2d) ≥ (d² + R_i² − R_max²)/(2d) from
// centre i, which grows with d, and a bisector beyond the cell's farthest vertex cuts nothing.
// Disks need not be disjoint; a cell dominated by its neighbours has area 0. Over the disks
// the areas sum to the region's area (to round-off). No allocation per cell.
PowerCells radical_voronoi(std::span<const double> x, std::span<const double> y,
                           std::span<const double> radius, const Box& region,
                           bool polygons = false);
// Ω_i of stress.particle_volume = "voronoi": the radical cell areas of the disks' current
// positions [m²].
std::vector<double> radical_voronoi_areas(const Particles& p, const Box& region);

// The Voronoi cell of seed k within the rectangle [x0, x0 + w] × [y0, y0 + h], clipped by every
// other seed: the O(S) reference of the tests.
std::vector<Point2> voronoi_cell(const std::vector<Point2>& seeds, std::size_t k, double x0,
                                 double y0, double w, double h);
double polygon_area(const std::vector<Point2>& polygon);
double polygon_area(std::span<const Point2> polygon);

// Coarse seeds of stress.voronoi_cell: a triangular lattice of spacing ≈ `spacing` fitted to the
// region (columns of spacing W/round(W/a), rows of H/round(H/(a√3/2))), even rows starting half a
// column in, odd rows on the left and right edges. Its cells are hexagons (half hexagons along
// the left and right edges), unlike the square grid's; no randomness, so no seed stream.
std::vector<Point2> lattice_seeds(const Box& region, double spacing);

// (seed index, fraction) of the segment a → b in each cell it crosses, fractions summing to 1.
std::vector<std::pair<std::int32_t, double>>
segment_voronoi_fractions(Point2 a, Point2 b, const std::vector<Point2>& seeds);

struct VoronoiStress {
    std::vector<Point2> seeds;
    PowerCells cells;               // polygons clipped to the region, with their areas [m²]
    std::vector<double> xx, xy, yy; // [Pa]; 0 in cells with no branch
};

VoronoiStress voronoi_stress(const Particles& p, const Bonds& b, double thickness,
                             const Box& region, const std::vector<Point2>& seeds);

} // namespace cdem
