// A model: the stores, the boundary sets and loads, and the clock. Nothing else lives between
// steps.
#pragma once

#include "bonds.hpp"
#include "boundary.hpp"
#include "contact.hpp"
#include "force_gather.hpp"
#include "interface.hpp"
#include "particles.hpp"
#include "settings.hpp"
#include "tools.hpp"

#include <cstdint>
#include <vector>

namespace cdem {

// A constant external force and torque on one disk (e.g. the cantilever's tip load).
struct PointLoad {
    std::int32_t particle;
    double fx = 0.0, fy = 0.0, torque = 0.0;
};

// Contact after failure and rigid tools (MODEL.md §4): off in elastic runs, where every touching
// pair is bonded.
struct ContactFamily {
    bool enabled = false;
    Contacts list;
    ContactLaw law{0.0, 0.0, 0.0, 0.0};
    std::vector<RigidTool> tools;
};

// The DDZM law of the interface bonds (MODEL.md §7). When enabled it owns the interface family:
// the beam loop skips those bonds.
struct InterfaceFamily {
    bool enabled = false;
    InterfaceLaw law{0.0, 0.0, 0.0, Softening::exponential, 0.0};
    std::vector<InterfaceEvent> events; // appended by each step, in bond order; the caller drains
    // interface_bonds of the store, kept by step() (interface_members): built on first use and
    // again whenever the number of bonds changes (bonds are only ever added, never erased)
    std::vector<std::int32_t> members;
    std::size_t members_of = 0; // the bond count `members` was built for (0: never built)
};

struct Model {
    Particles particles;
    Bonds bonds;
    std::vector<BoundarySet> boundaries;
    std::vector<PointLoad> loads;
    ContactFamily contact;
    InterfaceFamily interface;
    Damping damping{0.0, 0.0};
    double dt = 0.0;
    double time = 0.0;
    std::int64_t step = 0;
    double damping_work = 0.0; // energy dissipated by damping since t = 0 [J]
    // Scratch of the threaded beam loop (core/force_gather.hpp): no state, only memory reused
    // from step to step.
    BeamForceGather beam_gather;
};

} // namespace cdem
