// The debonding–matrix competition read off a failed specimen: how much of each fibre's
// interface came apart, and how the main crack relates to the fibres (does it run along their
// interfaces or through the matrix, and how many fibres does it link). A pure function of the
// positions, the bonds' final states and the fibres' circles: no I/O, no threads, no randomness.
//
// Definitions, and why:
// - An interface bond belongs to the fibre whose disk it holds: the fibre disk's centre lies in
//   (or nearest the edge of) that fibre's circle. Its place on the fibre is the polar angle of
//   the bond's midpoint around the fibre's centre, in the reference configuration (x0, y0), so
//   that pieces flying apart after the failure do not move it.
// - Each interface bond of a fibre stands for the arc halfway to its neighbours on either side
//   (the bonds sorted by angle, around the circle): the arcs tile 360°, whatever the spacing of
//   the disks. A fibre's debonded arc is the longest run of consecutive broken interface bonds,
//   the sum of their arcs: a crack that opened along the interface, where scattered broken bonds
//   count for the one they are. A fibre counts as debonded when that arc reaches the threshold
//   (failure.debond_arc).
// - The main crack's path is its simplified polyline (core/crack.hpp). A point of the path runs
//   along an interface when it lies within `band` of a fibre's edge, | |p − c| − r | ≤ band
//   (failure.interface_band mean diameters: the crack points next to an interface are the
//   broken bonds' midpoints on it and the centres of the first row of matrix disks, about one
//   mean radius out). The path is sampled every quarter of a mean radius (the midpoint of each
//   piece stands for it), so the fraction is a length fraction to that resolution. The fibres
//   the main crack links are those whose band one of its points enters: a crack that passes by a
//   fibre at more than the band goes through the matrix and does not count.
#pragma once

#include "bonds.hpp"
#include "geometry.hpp"
#include "particles.hpp"

#include <cstdint>
#include <vector>

namespace cdem {

struct DebondingOptions {
    double debond_arc = 30.0; // [°] a fibre whose longest debonded arc reaches this is debonded
    double band = 0.0;        // [m] half-width of the band along each fibre's edge
    double sample_step = 0.0; // [m] of the path's sampling (> 0)
};

struct DebondingMeasures {
    std::int64_t interface_bonds = 0;       // bonds of the interface family
    double debonded_fraction = 0.0;         // broken of those (NaN when there are none)
    double damaged_fraction = 0.0;          // damaged (D > 0) or broken of those (NaN: none)
    std::int64_t debonded_fibres = 0;       // fibres whose longest debonded arc ≥ debond_arc
    double largest_debonded_arc = 0.0;      // [°] the longest over the fibres (0: none broke)
    std::vector<double> fibre_debonded_arc; // [°] per fibre, in the fibres' order
    // The main crack (NaN, 0 when there is none, its path has no length or there are no
    // fibres):
    double path_interface_fraction = 0.0; // of its path's length within the band of a fibre
    std::int64_t linked_fibres = 0;       // fibres whose band its path enters
};

// path_x, path_y: the main crack's polyline (empty: no crack). Throws std::invalid_argument for
// a non-positive sample step or a negative band or arc.
DebondingMeasures debonding_measures(const Particles& p, const Bonds& b,
                                     const std::vector<Circle>& fibres,
                                     const std::vector<double>& path_x,
                                     const std::vector<double>& path_y,
                                     const DebondingOptions& options);

} // namespace cdem
