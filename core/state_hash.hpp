// A 64-bit FNV-1a hash of the bytes of the dynamic state: the determinism tests compare it with a
// committed constant, so any change of arithmetic or order shows up as a changed hash.
#pragma once

#include "model.hpp"

#include <cstdint>
#include <cstring>
#include <vector>

namespace cdem {

inline void hash_bytes(std::uint64_t& h, const void* data, std::size_t n) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < n; ++k) {
        h ^= bytes[k];
        h *= 1099511628211ULL;
    }
}

template <class T>
void hash_array(std::uint64_t& h, const std::vector<T>& v) {
    hash_bytes(h, v.data(), v.size() * sizeof(T));
}

inline std::uint64_t state_hash(const Model& m) {
    std::uint64_t h = 14695981039346656037ULL;
    const Particles& p = m.particles;
    for (const auto* v : {&p.x, &p.y, &p.phi, &p.vx, &p.vy, &p.omega, &p.fx, &p.fy, &p.torque})
        hash_array(h, *v);
    hash_array(h, m.bonds.state);
    hash_bytes(h, &m.time, sizeof m.time);
    return h;
}

} // namespace cdem
