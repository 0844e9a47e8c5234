// Rigid tools (MODEL.md §4, §8): rigid disks (indenter cylinder, 3-point-bending rollers) and
// half-planes (a base), moved along a prescribed history, touching the disks through the contact
// law of core/contact.hpp (same normal spring, friction and dashpot) and reporting their reaction.
//
// A tool is the body "j" of core/contact.hpp's conventions, of infinite mass and without spin:
// n̂ points from the disk to the tool, the contact point is the centre of the overlap (lever arm
// a = R − δ/2 on the disk), the force on the disk is −F_n n̂ + F_t t̂ with torque a F_t. The
// reaction is what the disks exert on the tool: minus the sum of the forces the tool applies.
//
// In the step: move_tools(tools, time, Δt) after kick_and_drift (tools go from t to t + Δt, like
// the drifted disks), then accumulate_tool_forces(tools, particles, law, Δt) beside the contact
// loop, before the point loads. Contacts are searched by brute force over all disks each step,
// O(N) per tool (a few ns per disk: streaming x, y, R).
#pragma once

#include "boundary.hpp"
#include "contact.hpp"
#include "particles.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace cdem {

enum class ToolShape : std::uint8_t { disk, half_plane };

// Prescribed displacement u(t) of a tool from its reference position, the sum of two parts:
// a velocity (vx, vy) reached from rest by a linear ramp over ramp_time and then kept
// (u = ½ v t²/t_r during the ramp, v (t − t_r/2) after), and a displacement history of
// core/boundary.hpp (ramp, cruise, stop at (ux, uy) at its duration). Both zero: a fixed tool.
struct ToolMotion {
    double vx = 0.0, vy = 0.0; // cruise velocity [m/s]
    double ramp_time = 0.0;    // [s]
    BoundaryMotion history;    // [m], [s]
};

Vec2 tool_displacement(const ToolMotion& m, double t);

struct RigidTool {
    std::string name;
    ToolShape shape = ToolShape::disk;
    // Reference position (t = 0): the centre of a disk, a point of a half-plane's boundary line
    // [m].
    double x0 = 0.0, y0 = 0.0;
    double radius = 0.0; // disk [m]
    // Half-plane: unit normal pointing out of the solid, towards the disks it supports. A disk
    // whose centre is at height h = (x − x_tool)·n̂_plane overlaps it by δ = R − h.
    double normal_x = 0.0, normal_y = 1.0;
    ToolMotion motion;

    // Current position and the velocity over the last step (set by move_tools).
    double x = 0.0, y = 0.0;
    double vx = 0.0, vy = 0.0;

    // From the last accumulate_tool_forces: the force [N] the disks exert on the tool and its
    // moment [N m] about the current position (x, y); the contact elastic energy [J] and the
    // number of disks touching.
    double reaction_x = 0.0, reaction_y = 0.0, reaction_torque = 0.0;
    double elastic_energy = 0.0;
    std::size_t touching = 0;
    // Cumulative since construction [J]: work done by the tool on the disks (trapezoidal in the
    // reaction over each step's tool displacement), dissipation by slip and by the dashpot.
    double work = 0.0, friction_work = 0.0, damping_work = 0.0;

    // Disks touching at the last evaluation (ascending) and their contact history: tangential
    // springs s [m] and dashpot forces [N].
    std::vector<std::int32_t> contact_disk;
    std::vector<double> contact_tangential, contact_dashpot_force;
    std::vector<std::int32_t> scratch_disk;
    std::vector<double> scratch_tangential, scratch_dashpot_force;
};

// A rigid disk tool of centre (cx, cy) and radius r, at its reference position.
RigidTool make_disk_tool(std::string name, double cx, double cy, double r, ToolMotion motion = {});
// A half-plane through (px, py) with outward normal (nx, ny) (normalised here).
RigidTool make_half_plane(std::string name, double px, double py, double nx, double ny,
                          ToolMotion motion = {});

// Places every tool at its prescribed position at time + dt and sets its velocity to the step's
// mean, (u(t + Δt) − u(t))/Δt; dt = 0 places it at u(time) at rest.
void move_tools(std::vector<RigidTool>& tools, double time, double dt);

// Adds the tool–disk contact forces and torques to the particle store and updates each tool's
// reaction, energy and work. dt as in accumulate_contact_forces (0: no history advanced).
void accumulate_tool_forces(std::vector<RigidTool>& tools, Particles& p, const ContactLaw& law,
                            double dt);

} // namespace cdem
