#include "tools.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace cdem {

Vec2 tool_displacement(const ToolMotion& m, double t) {
    double along = 0.0; // distance per unit velocity covered by the ramped velocity part
    if (t > 0.0) {
        const double tr = m.ramp_time;
        along = (tr > 0.0 && t < tr) ? 0.5 * t * t / tr : t - 0.5 * std::max(tr, 0.0);
    }
    const double f =
        (m.history.ux == 0.0 && m.history.uy == 0.0) ? 0.0 : motion_fraction(m.history, t);
    return {m.vx * along + m.history.ux * f, m.vy * along + m.history.uy * f};
}

RigidTool make_disk_tool(std::string name, double cx, double cy, double r, ToolMotion motion) {
    RigidTool t;
    t.name = std::move(name);
    t.shape = ToolShape::disk;
    t.x0 = t.x = cx;
    t.y0 = t.y = cy;
    t.radius = r;
    t.motion = std::move(motion);
    return t;
}

RigidTool make_half_plane(std::string name, double px, double py, double nx, double ny,
                          ToolMotion motion) {
    RigidTool t;
    t.name = std::move(name);
    t.shape = ToolShape::half_plane;
    t.x0 = t.x = px;
    t.y0 = t.y = py;
    const double norm = std::hypot(nx, ny);
    t.normal_x = nx / norm;
    t.normal_y = ny / norm;
    t.motion = std::move(motion);
    return t;
}

void move_tools(std::vector<RigidTool>& tools, double time, double dt) {
    for (auto& t : tools) {
        const Vec2 now = tool_displacement(t.motion, time);
        const Vec2 next = tool_displacement(t.motion, time + dt);
        t.x = t.x0 + next.x;
        t.y = t.y0 + next.y;
        t.vx = dt > 0.0 ? (next.x - now.x) / dt : 0.0;
        t.vy = dt > 0.0 ? (next.y - now.y) / dt : 0.0;
    }
}

namespace {

void one_tool(RigidTool& t, Particles& p, const ContactLaw& law, double dt) {
    const bool friction = law.friction > 0.0 && law.tangential_ratio > 0.0;
    const bool damped = law.damping > 0.0;
    const double kt = law.tangential_ratio * law.normal_stiffness;
    const bool disk = t.shape == ToolShape::disk;
    const double px = t.normal_x, py = t.normal_y;
    const double prev_rx = t.reaction_x, prev_ry = t.reaction_y;

    auto& new_disk = t.scratch_disk;
    auto& new_tangential = t.scratch_tangential;
    auto& new_dashpot_force = t.scratch_dashpot_force;
    new_disk.clear();
    new_tangential.clear();
    new_dashpot_force.clear();
    std::size_t old = 0;
    double friction_work = 0.0, damping_work = 0.0, energy = 0.0;
    double rx = 0.0, ry = 0.0, rt = 0.0;
    // A disk that stopped touching releases its spring (counted as frictional work).
    auto release_before = [&](std::size_t k) {
        while (old < t.contact_disk.size() && static_cast<std::size_t>(t.contact_disk[old]) < k) {
            const double s = t.contact_tangential[old++];
            friction_work += 0.5 * kt * s * s;
        }
    };

    const std::size_t n = p.size();
    for (std::size_t k = 0; k < n; ++k) {
        double overlap, nx, ny, arm_tool = 0.0;
        if (disk) {
            const double dx = t.x - p.x[k], dy = t.y - p.y[k];
            const double reach = t.radius + p.radius[k];
            const double d2 = dx * dx + dy * dy;
            if (d2 >= reach * reach)
                continue;
            const double d = std::sqrt(d2);
            nx = 1.0, ny = 0.0;
            if (d > 0.0)
                nx = dx / d, ny = dy / d;
            overlap = reach - d;
            arm_tool = t.radius - 0.5 * overlap;
        } else {
            const double h = (p.x[k] - t.x) * px + (p.y[k] - t.y) * py;
            overlap = p.radius[k] - h;
            if (overlap <= 0.0)
                continue;
            nx = -px, ny = -py;
        }
        release_before(k);
        double s = 0.0, dashpot_force = 0.0;
        if (old < t.contact_disk.size() && static_cast<std::size_t>(t.contact_disk[old]) == k) {
            s = t.contact_tangential[old];
            dashpot_force = t.contact_dashpot_force[old++];
        }

        const double tx = -ny, ty = nx;
        const double arm = p.radius[k] - 0.5 * overlap;
        double vn = 0.0, vt = 0.0, dashpot = 0.0;
        if (friction || damped) {
            const double dvx = t.vx - p.vx[k], dvy = t.vy - p.vy[k];
            vn = dvx * nx + dvy * ny;
            vt = dvx * tx + dvy * ty - p.omega[k] * arm;
            if (damped)
                dashpot = contact_dashpot(law, p.mass[k]);
        }
        const ContactResponse r =
            contact_response(overlap, vn, vt, {s, dashpot_force}, dashpot, law, dt);
        const double fx = -r.normal * nx + r.tangential * tx;
        const double fy = -r.normal * ny + r.tangential * ty;
        p.fx[k] += fx;
        p.fy[k] += fy;
        p.torque[k] += arm * r.tangential;
        // Reaction on the tool and its moment about (x, y), the force acting at the contact point.
        rx -= fx;
        ry -= fy;
        if (disk) {
            rt += arm_tool * r.tangential; // (−a_T n̂) × (F_n n̂ − F_t t̂)
        } else {
            const double cx = p.x[k] + arm * nx - t.x, cy = p.y[k] + arm * ny - t.y;
            rt += cx * (-fy) - cy * (-fx);
        }
        energy += r.energy;
        friction_work += r.friction_work;
        damping_work += r.damping_work;
        new_disk.push_back(static_cast<std::int32_t>(k));
        new_tangential.push_back(s);
        new_dashpot_force.push_back(dashpot_force);
    }
    release_before(n);
    std::swap(t.contact_disk, new_disk);
    std::swap(t.contact_tangential, new_tangential);
    std::swap(t.contact_dashpot_force, new_dashpot_force);

    t.reaction_x = rx;
    t.reaction_y = ry;
    t.reaction_torque = rt;
    t.elastic_energy = energy;
    t.touching = t.contact_disk.size();
    t.friction_work += friction_work;
    t.damping_work += damping_work;
    // The tool applies −R to the disks while moving by v Δt: trapezoidal in R over the step.
    t.work -= 0.5 * ((prev_rx + rx) * t.vx + (prev_ry + ry) * t.vy) * dt;
}

} // namespace

void accumulate_tool_forces(std::vector<RigidTool>& tools, Particles& p, const ContactLaw& law,
                            double dt) {
    for (auto& t : tools)
        one_tool(t, p, law, dt);
}

} // namespace cdem
