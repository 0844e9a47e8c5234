// The particle store: one contiguous array per property, indexed by a dense particle id.
// Hot loops (forces, integration) touch only the arrays they need; nothing here is a per-particle
// heap object. MODEL.md §1 (disks as cylinders of thickness e), §4 (equations of motion).
#pragma once

#include <cstddef>
#include <cstdint>
#include <numbers>
#include <vector>

namespace cdem {

enum class Phase : std::uint8_t { matrix = 0, fibre = 1 };

// Degrees of freedom as bits: a set bit in Particles::held means the velocity of that DOF is
// prescribed (zero or a boundary motion) instead of integrated from the force.
namespace dof {
inline constexpr std::uint8_t x = 1;
inline constexpr std::uint8_t y = 2;
inline constexpr std::uint8_t rotation = 4;
inline constexpr std::uint8_t all = x | y | rotation;
} // namespace dof

struct Particles {
    // state
    std::vector<double> x, y, phi;      // centre [m], rotation [rad] (unwrapped)
    std::vector<double> vx, vy, omega;  // velocity [m/s], spin [rad/s]
    std::vector<double> fx, fy, torque; // total force [N] and torque [N m] of the current step
    std::vector<double> x0, y0, phi0;   // reference configuration, for displacements
    // properties
    std::vector<double> radius;  // [m]
    std::vector<double> mass;    // m = ρ π R² e [kg]
    std::vector<double> inertia; // J = ½ m R² [kg m²]
    std::vector<Phase> phase;
    std::vector<std::uint8_t> held; // dof:: bits with prescribed velocity

    [[nodiscard]] std::size_t size() const { return x.size(); }

    // The disks k with keep[k], in order, renumbered densely: every per-disk array is copied, so
    // a new field of the store is added here once (and in add()).
    [[nodiscard]] Particles subset(const std::vector<char>& keep) const {
        Particles out;
        auto copy = [&](auto& to, const auto& from) {
            for (std::size_t k = 0; k < from.size(); ++k)
                if (keep[k])
                    to.push_back(from[k]);
        };
        copy(out.x, x), copy(out.y, y), copy(out.phi, phi);
        copy(out.vx, vx), copy(out.vy, vy), copy(out.omega, omega);
        copy(out.fx, fx), copy(out.fy, fy), copy(out.torque, torque);
        copy(out.x0, x0), copy(out.y0, y0), copy(out.phi0, phi0);
        copy(out.radius, radius), copy(out.mass, mass), copy(out.inertia, inertia);
        copy(out.phase, phase), copy(out.held, held);
        return out;
    }

    // Appends a disk at rest and returns its id. MODEL.md §1: m = ρ π R² e, J = ½ m R².
    std::int32_t add(double cx, double cy, double r, double density, double thickness,
                     Phase p = Phase::matrix) {
        const double m = density * std::numbers::pi * r * r * thickness;
        for (auto* v : {&x, &x0})
            v->push_back(cx);
        for (auto* v : {&y, &y0})
            v->push_back(cy);
        for (auto* v : {&phi, &phi0, &vx, &vy, &omega, &fx, &fy, &torque})
            v->push_back(0.0);
        radius.push_back(r);
        mass.push_back(m);
        inertia.push_back(0.5 * m * r * r);
        phase.push_back(p);
        held.push_back(0);
        return static_cast<std::int32_t>(x.size() - 1);
    }
};

} // namespace cdem
