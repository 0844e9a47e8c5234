// Mesoscale Love–Weber stress on the Voronoi cells of coarse seeds (MODEL.md §6): the second
// tessellation of the scale study. A cell is the region clipped by the bisector half-planes of
// every other seed (exact, no coordinate snapping; tests compare its neighbours with
// Boost.Polygon's Voronoi builder); a bond's branch is shared by the length of it that lies in
// each cell, found by walking the segment from seed to nearer seed.
#pragma once

#include "bonds.hpp"
#include "particles.hpp"

#include <cstdint>
#include <utility>
#include <vector>

namespace cdem {

struct Point2 {
    double x, y;
};

struct VoronoiStress {
    std::vector<Point2> seeds;
    std::vector<std::vector<Point2>> cells; // polygons, counter-clockwise, clipped to the region
    std::vector<double> area;               // [m²]
    std::vector<double> xx, xy, yy;         // [Pa]
};

// The Voronoi cell of seed k within the rectangle [x0, x0 + w] × [y0, y0 + h].
std::vector<Point2> voronoi_cell(const std::vector<Point2>& seeds, std::size_t k, double x0,
                                 double y0, double w, double h);
double polygon_area(const std::vector<Point2>& polygon);

// (seed index, fraction) of the segment a → b in each cell it crosses, fractions summing to 1.
std::vector<std::pair<std::int32_t, double>>
segment_voronoi_fractions(Point2 a, Point2 b, const std::vector<Point2>& seeds);

VoronoiStress voronoi_stress(const Particles& p, const Bonds& b, double thickness, double x0,
                             double y0, double w, double h, const std::vector<Point2>& seeds);

} // namespace cdem
