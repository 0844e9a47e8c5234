// Boundary sets (MODEL.md §4): groups of disks chosen by geometry, with held degrees of freedom
// driven by a prescribed displacement history, and their observables (reaction, mean displacement).
#pragma once

#include "particles.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace cdem {

// How the velocity rises from rest over a ramp of length t_r (and falls back to rest, mirrored):
// linear: constant acceleration, v = v_c u with u = t/t_r (the trapezoidal velocity profile);
// smooth: acceleration ∝ 1 − cos 2πu, v = v_c (u − sin(2πu)/2π), so acceleration and jerk are
// continuous too. A ramp excites the elastic modes of period P by about (P/t_r)^k, k = 1 for linear
// and 3 for smooth. Both cover v_c t_r/2 over a ramp, so the cruise speed v_c is the same.
enum class RampShape { linear, smooth };

// Displacement history of a set's held translational DOFs: accelerates from rest over
// ramp_fraction·duration, cruises, decelerates and stops exactly at (ux, uy) at t = duration,
// then holds. Zero (ux, uy) holds the set fixed.
struct BoundaryMotion {
    double ux = 0.0, uy = 0.0;
    double duration = 0.0;
    double ramp_fraction = 0.0;
    RampShape ramp = RampShape::linear;
};

// Fraction in [0, 1] of the final displacement reached at time t.
double motion_fraction(const BoundaryMotion& m, double t);

struct BoundarySet {
    std::string name;
    std::vector<std::int32_t> members;
    std::uint8_t held = 0; // dof:: bits held on every member; 0: an observation-only set
    BoundaryMotion motion;
    // observables, updated every step by measure_reactions()
    double reaction_x = 0.0, reaction_y = 0.0, reaction_torque = 0.0;
};

enum class Edge { left, right, bottom, top };

struct Bounds {
    double xmin, xmax, ymin, ymax; // of the disks' rims
};
Bounds specimen_bounds(const Particles& p);

// Disks whose rim lies within `depth` of the given edge of the specimen's bounding box.
std::vector<std::int32_t> select_near_edge(const Particles& p, Edge edge, double depth);

// Marks the set's DOFs as held in the particle store.
void hold(const BoundarySet& set, Particles& p);

struct Vec2 {
    double x, y;
};
Vec2 mean_displacement(const Particles& p, const std::vector<std::int32_t>& members);
Vec2 mean_reference_position(const Particles& p, const std::vector<std::int32_t>& members);

} // namespace cdem
