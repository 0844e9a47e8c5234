// Seeds are derived, never drawn: seed(stream) = mix(base seed, stream name, index). Every consumer
// of randomness names its stream here, so that one consumer's draws never shift another's, and a
// realisation can be re-run alone (HOOMD's idea). Engines are Boost.Random's mt19937_64 fed with a
// derived seed; distributions are Boost.Random's, whose algorithms do not change with the standard
// library.
#pragma once

#include <cstdint>
#include <string_view>

namespace cdem::seeds {

// The registry of named streams.
inline constexpr std::string_view packing_radii = "packing.radii";
inline constexpr std::string_view packing_positions = "packing.positions";
inline constexpr std::string_view packing_velocities = "packing.velocities";
inline constexpr std::string_view fibre_layout = "fibre_layout";
// packing.seed of the k-th calibration packing (and of the fresh packings that verify it, from
// index calibration.packings on).
inline constexpr std::string_view calibration_packing = "calibration.packing";
// A study's realisations (studies/study.hpp): the cell's base seed, and from it the packing.seed
// and fibres.seed of realisation r.
inline constexpr std::string_view study_cell = "study.cell";
inline constexpr std::string_view study_packing = "study.packing";
inline constexpr std::string_view study_fibre_layout = "study.fibre_layout";
// The bootstrap resamples of a study's statistics (studies/analysis.hpp), per cell and quantity.
inline constexpr std::string_view stats_bootstrap = "stats.bootstrap";

// SplitMix64's finaliser: a bijection of 64-bit words with full avalanche.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

constexpr std::uint64_t fnv1a(std::string_view text) {
    std::uint64_t h = 14695981039346656037ULL;
    for (const char c : text) {
        h ^= static_cast<unsigned char>(c);
        h *= 1099511628211ULL;
    }
    return h;
}

constexpr std::uint64_t derive(std::uint64_t seed, std::string_view stream,
                               std::uint64_t index = 0) {
    return splitmix64(splitmix64(splitmix64(seed) ^ fnv1a(stream)) ^ index);
}

} // namespace cdem::seeds
