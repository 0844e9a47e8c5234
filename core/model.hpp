// A model: the stores, the boundary sets and loads, and the clock. Nothing else lives between
// steps.
#pragma once

#include "bonds.hpp"
#include "boundary.hpp"
#include "particles.hpp"
#include "settings.hpp"

#include <cstdint>
#include <vector>

namespace cdem {

// A constant external force and torque on one disk (e.g. the cantilever's tip load).
struct PointLoad {
    std::int32_t particle;
    double fx = 0.0, fy = 0.0, torque = 0.0;
};

struct Model {
    Particles particles;
    Bonds bonds;
    std::vector<BoundarySet> boundaries;
    std::vector<PointLoad> loads;
    Damping damping{0.0, 0.0};
    double dt = 0.0;
    double time = 0.0;
    std::int64_t step = 0;
};

} // namespace cdem
