// Random disk packings by the Lubachevsky–Stillinger algorithm (MODEL.md §2): event-driven
// hard-disk dynamics in a box while all radii grow in proportion, R_i(t) = s(t) R_i*, until the
// target compacity (s = 1) or jamming. The result is the "equivalent continuous domain" of
// MODEL.md §1 before bonding.
#pragma once

#include "particles.hpp"
#include "settings.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace cdem {

struct PackingStats {
    double final_scale;      // s at the end (1 unless jammed)
    double compacity;        // Σ π R² / box area
    std::int64_t collisions; // disk–disk and disk–wall
    std::int64_t events;     // events processed: collisions, cell crossings, re-predictions
    bool jammed;             // stopped by max_collisions_per_disk before s = 1
    double sigma_parameter;  // σ/R̄ used to draw the radii (after the correction)
};

struct Packing {
    Particles particles;
    double width, height; // box [0, width] × [0, height] [m]
    PackingStats stats;
};

// Realised std/σ of a normal truncated at ±a σ: √(1 − 2aφ(a)/(2Φ(a) − 1)) (0.8796 at a = 2).
double truncated_normal_std_ratio(double a);

// The target radii R_i* (mean ≈ R̄), drawn from the packing.radii stream.
std::vector<double> draw_radii(const PackingSettings& s);

// Deterministic: the same settings give the same bytes. Disks get density and thickness for
// their mass (MODEL.md §1), phase matrix.
Packing generate_packing(const PackingSettings& s, double density, double thickness);

// --- the event-driven core, exposed for tests ---------------------------------------------
// Time τ ≥ 0 until two growing disks touch: the smallest non-negative root of
// (w·w − g²)τ² + 2(r·w − σg)τ + (r·r − σ²) = 0 (MODEL.md §2, step 4) with r = x_j − x_i,
// w = v_j − v_i, σ = current sum of radii, g = its growth speed; +∞ when they never touch.
// Inline: it is the innermost loop of the generator.
inline double pair_collision_time(double rx, double ry, double wx, double wy, double sigma,
                                  double g) {
    const double b = rx * wx + ry * wy - sigma * g;
    const double a = wx * wx + wy * wy - g * g;
    if (b >= 0.0 && a >= 0.0)
        return std::numeric_limits<double>::infinity(); // receding
    const double c = rx * rx + ry * ry - sigma * sigma;
    if (b < 0.0) {
        if (c <= 0.0)
            return 0.0; // touching or a rounding error inside, approaching: now
        const double disc = b * b - a * c;
        if (disc < 0.0)
            return std::numeric_limits<double>::infinity(); // they miss
        return c / (-b + std::sqrt(disc));                  // stable form of the smaller root
    }
    // Receding, but the growth is faster than the relative speed (a < 0): the positive root,
    // in the form that is stable for b ≥ 0 (the other form is 0/0 at contact).
    // max(·, 0): at contact, separating at exactly the growth speed, rounding can make the
    // discriminant −1e-30 and the root NaN.
    return (b + std::sqrt(std::max(b * b - a * c, 0.0))) / -a;
}

// pair_collision_time of n pairs on lanes (core/lanes.hpp): tau[q] is, bit for bit,
// pair_collision_time(rx[q], ry[q], wx[q], wy[q], scale · radius_sum[q], growth · radius_sum[q]);
// n a multiple of 4. How the generator scans a disk's neighbours.
struct PairLanes {
    double *rx = nullptr, *ry = nullptr, *wx = nullptr, *wy = nullptr, *radius_sum = nullptr;
    double* tau = nullptr; // out
};
void pair_collision_times(const PairLanes& pairs, double scale, double growth, std::size_t n);

// A hard-disk state at one instant (reduced units, scale ≤ 1), to check the event-driven core.
struct HardDisks {
    std::vector<double> x, y, vx, vy, radius; // radius: R* (the current radius is scale·R*)
    double scale, growth, width, height;
};
struct Collision {
    double time;
    std::int32_t i, j; // j < 0: a wall (−1 left, −2 right, −3 bottom, −4 top)
};
// The earliest collision as the generator predicts it (cell lists, one event per disk)...
Collision next_collision(const HardDisks& state);
// ...and by brute force over all pairs and walls.
Collision next_collision_brute_force(const HardDisks& state);

} // namespace cdem
