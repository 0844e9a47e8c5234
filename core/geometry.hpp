// Specimen geometry and fibre layouts (MODEL.md §8): where the fibres of a composite specimen
// sit, which disks of a packing belong to them, and holes cut out of a packing. Fibres are made
// of disks: a disk whose centre falls in a fibre circle (distance ≤ radius) belongs to the fibre
// phase; bonds between phases then get their family from core/bonding.hpp (family_of). Layouts
// draw from their own seed stream (seeds::fibre_layout), independent of the packing streams, so a
// fibre layout can be changed without moving a single disk and vice versa.
#pragma once

#include "particles.hpp"
#include "settings.hpp"

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace cdem {

struct Circle {
    double x, y, radius; // centre [m], radius [m]
};

struct Box {
    double xmin, ymin, xmax, ymax; // [m]
    [[nodiscard]] double width() const { return xmax - xmin; }
    [[nodiscard]] double height() const { return ymax - ymin; }
};

// No defaults here: config/keys.cpp owns them (ARCHITECTURE.md, "Settings carry no defaults").
struct FibreLayoutSettings {
    std::string arrangement; // "none", "single", "random", "square", "hexagonal"
    double radius;           // fibre radius r_f [m]
    double volume_fraction;  // target V_f (area of circles / box area): random, square, hexagonal
    double min_gap;          // minimum gap between fibre circles [m]
    double edge_gap;         // minimum gap between a fibre circle and the box edge [m]
    double jitter;           // square/hexagonal: each centre moves uniformly within a disk of this
                             // radius [m] (0: none), re-drawn while it would break a gap
    std::int64_t max_attempts; // random: candidate centres drawn (accepted or not) before giving up
};

inline constexpr std::array<std::string_view, 5> fibre_arrangements = {"none", "single", "random",
                                                                       "square", "hexagonal"};
inline constexpr std::array<std::string_view, 2> fibre_preset_names = {"dense", "dilute"};

// The reference study's random fibre arrays (MODEL.md §8) for fibre radius r_f:
//   "dense":  random, V_f = 0.40, min_gap = 0.1 r_f, edge_gap = 0.05 r_f;
//   "dilute": random, V_f = 0.10, min_gap = 1.0 r_f, edge_gap = 0.5 r_f;
// both with max_attempts = 10⁶ and no jitter. Reasons in geometry.cpp. Throws
// std::invalid_argument for another name (the message lists the accepted ones) or r_f ≤ 0.
FibreLayoutSettings fibre_preset(std::string_view name, double fibre_radius);

// The [fibres] keys in metres (they are in mean disk radii and fibre radii): the presets "dense"
// and "dilute" expanded, any other arrangement as given.
FibreLayoutSettings fibre_layout_settings(const FibreSettings& f, double mean_radius);

// The requested layout cannot be built (geometrically impossible, or random sequential addition
// ran out of attempts). The message names the numbers and what to change.
class LayoutError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

struct FibreLayout {
    std::vector<Circle> fibres; // in placement order (random) or row by row, bottom to top
    double fraction_of_box;     // Σ π r² / box area: the realised V_f of the circles
    double min_gap;             // smallest gap between two circles (+inf with fewer than 2)
    double min_edge_gap;        // smallest gap between a circle and the box edge (+inf if none)
};

// Deterministic: the same settings, box and seed give the same layout bit for bit. Randomness
// comes from one mt19937_64 seeded with seeds::derive(seed, seeds::fibre_layout).
// - none: no fibre.
// - single: one fibre at the box centre; V_f follows from the radius (volume_fraction unused).
// - random: random sequential addition (RSA) of whole circles, uniformly in the region where
//   edge_gap holds, each kept when it is at least min_gap from all placed ones, until
//   round(V_f · area / (π r²)) circles are placed; throws LayoutError after max_attempts
//   candidates, and up front (check_layout_feasible) when the count cannot be reached at all.
// - square / hexagonal: a regular array whose unit cell holds V_f (square pitch a = r √(π/V_f);
//   hexagonal pitch a = r √(2π/(√3 V_f)), rows a √3/2 apart, alternate rows shifted by a/2),
//   as many cells per side as round(side / cell), centred in the box (rows or columns dropped if
//   the edge gap would break), then optional jitter. A box of whole cells holds exactly V_f;
//   another box differs by its edge cells (fraction_of_box tells). Throws LayoutError if
//   a − 2r < min_gap, or if a jittered centre breaks a gap in 1000 draws.
// Throws std::invalid_argument for malformed settings (unknown arrangement, r ≤ 0, V_f outside
// (0, 1), negative gaps or jitter, max_attempts < 1, empty box).
FibreLayout generate_fibre_layout(const FibreLayoutSettings& s, const Box& box, std::uint64_t seed);

// Everything generate_fibre_layout refuses before its first draw, without placing anything: the
// malformed settings (std::invalid_argument), a circle that does not fit, a random target below
// half a fibre, above Fejes Tóth's bound or above the saturation of random sequential addition
// (area fraction 0.547 of the effective disks r + min_gap/2 in the region they can occupy), an
// array pitch that breaks min_gap (LayoutError). What remains possible may still fail on a seed
// (random sequential addition out of attempts, a jitter that cannot be drawn).
void check_layout_feasible(const FibreLayoutSettings& s, const Box& box);

// Gap between two circles, |c_b − c_a| − r_a − r_b, and between a circle and the box edge: the
// definitions generate_fibre_layout enforces and reports.
double circle_gap(const Circle& a, const Circle& b);
double edge_gap(const Circle& c, const Box& box);
// The realised statistics of any set of circles (fraction_of_box, min_gap, min_edge_gap).
FibreLayout measure_layout(std::vector<Circle> fibres, const Box& box);

// A point belongs to a circle when its distance to the centre is at most the radius (MODEL.md §8).
inline bool contains(const Circle& c, double x, double y) {
    const double dx = x - c.x, dy = y - c.y;
    return dx * dx + dy * dy <= c.radius * c.radius;
}

// Phases (MODEL.md §8): disks whose centres fall in a fibre circle get Phase::fibre, all others
// Phase::matrix (earlier phases are overwritten). Call before bonding, so that bond families
// follow the phases.
void assign_fibre_phase(Particles& p, const std::vector<Circle>& fibres);

// Holes (the plate with a hole of MODEL.md §8): a copy of the store without the disks whose
// centres fall in any hole (same rule as contains), ids renumbered densely, order kept. Call
// before bonding: bonds refer to disk ids.
Particles remove_disks_in_holes(const Particles& p, const std::vector<Circle>& holes);

struct PhaseReport {
    double fibre_fraction_disks; // fibre-phase disk area / all disk area (from Particles::phase)
    std::int64_t fibre_disks;    // disks of phase fibre
    std::int64_t n_fibres;       // fibre circles
    std::int64_t min_disks_per_fibre; // fewest disk centres in one circle (0 if no fibre): a fibre
                                      // held by a handful of disks is not resolved
    std::int64_t empty_fibres;        // circles that hold no disk centre at all
};
PhaseReport phase_report(const Particles& p, const std::vector<Circle>& fibres);

} // namespace cdem
