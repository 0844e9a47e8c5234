// Requests no run can meet, found from the settings alone before any work: a packing denser than
// random disks jam, fibres or a hole that do not fit the specimen, fibre layouts no placement
// reaches, radii that go negative, a run larger than the machine's memory. Each would otherwise
// surface late — after minutes of packing, as a silently looser packing, or as an allocation
// failure — or not at all. Key ranges (config/keys.cpp) catch what one key alone gets wrong
// (non-positive moduli and strengths, a time step above stability); these are the checks that
// need several keys together.
#pragma once

#include "geometry.hpp"
#include "settings.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace cdem {

// Random packings of polydisperse disks jam below this area fraction (MODEL.md §2): the
// Lubachevsky–Stillinger packer stops at jamming, so a larger packing.target_compacity would
// silently give a looser packing than asked. Measured with `cdem pack` on 1000 disks at the
// default growth rate: radius_cov 0.3 jams at 0.836, radius_cov 0 at 0.857 (for a target of
// 0.88 or 0.9); only near-monodisperse disks that crystallise approach the hexagonal 0.9069,
// which the key's range allows for radius_cov below monodisperse_cov.
inline constexpr double random_jamming_bound = 0.88;
inline constexpr double monodisperse_cov = 0.05;

// A hole's radius is at least one mean disk diameter (a smaller one removes at most a disk or
// two) and leaves at least min_ligament_diameters mean diameters of material to every edge.
inline constexpr double min_ligament_diameters = 2.0;

// Memory of one run: a fixed part and a part per disk (particles, bonds, neighbour lists, the
// frames and curves of the record, the RDEF snapshots). Measured as the largest resident set of
// `cdem run configs/cases/single_fibre.toml` (failure, contacts): 24.8 MB at 2500 disks, 37.5 MB
// at 10⁴ (1.7 kB per disk); the estimate rounds both up.
inline constexpr double memory_base_bytes = 32.0 * (1 << 20);
inline constexpr double memory_bytes_per_disk = 2048.0;

// The disks the specimen will have before a hole is cut (packing.disks, or the lattice's count).
std::int64_t expected_disks(const RunSettings& s);
// The mean disk radius [m]: packing.mean_radius, or the lattice's specimen.disk_radius.
double expected_mean_radius(const RunSettings& s);
// The box the specimen will have: exact for a lattice; for a packing the box sized for the
// expected disk area N π R̄² (1 + σ²) at the target compacity (the drawn radii move it by
// O(1/√N)), σ the realised relative std of the truncated normal radii.
Box expected_box(const RunSettings& s);

// What cannot be met, one message per finding naming the keys, their values and what would be
// accepted; empty when the request is feasible. Pure: the settings alone decide.
std::vector<std::string> infeasible_requests(const RunSettings& s);

// Why `s` cannot run with loading.solver = "quasi-static" (an elastic protocol, or indentation),
// naming the keys and what is accepted; empty if it can (or uses another solver). One of the
// infeasible requests above, and checked again by run_quasi_static (core/quasi_static.hpp). Here
// rather than there, so that what validates a config needs no linear algebra.
std::string quasi_static_refusal(const RunSettings& s);

// Estimated peak memory of one run of these settings [bytes].
double memory_estimate_bytes(const RunSettings& s);
// The memory this process may use [bytes]: physical memory, or the cgroup's limit when lower.
double machine_memory_bytes();

} // namespace cdem
