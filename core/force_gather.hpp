// The workspace of the threaded beam loop (core/step.hpp, accumulate_beam_forces with threads).
//
// One thread adds each bond's force to its two disks as it goes, in bond order. Threads cannot:
// two bonds of one disk on two threads would race, and atomic adds would sum in whatever order
// the threads arrive, so the bits would change from run to run. Instead the loop runs in two
// passes: every bond's response is computed into per-bond arrays (threads take blocks of bonds),
// then every disk gathers the responses of its bonds (threads take ranges of disks), walking
// them in ascending bond id with the same additions the one-thread loop makes on that disk. Each
// disk sums the same terms in the same order as the scatter, so the forces are bitwise those of
// one thread, whatever the thread count.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace cdem {

struct BeamForceGather {
    // Incidence of the bonds on the disks, as compressed rows: the bonds of disk d are
    // incidence[first[d]] … incidence[first[d + 1] − 1], in ascending bond id, each stored as
    // 2 k + end (end 0: d is the bond's disk i, 1: its disk j). Built from the bond endpoints,
    // again whenever the number of bonds or disks changes (bonds are only ever added).
    std::vector<std::int64_t> first;
    std::vector<std::uint32_t> incidence;
    std::size_t built_for_bonds = 0, built_for_disks = 0;
    // Per bond, the last pass's response: force on disk i (on j the opposite) and the two
    // torques, together, since a disk reads all of one bond's at once and its bonds lie anywhere
    // in the store (32 B: half a cache line, never two); carries = 0 for a bond that adds nothing
    // (broken, or left to the interface loop).
    struct alignas(32) Response {
        double fx, fy, torque_i, torque_j;
    };
    std::vector<Response> response;
    std::vector<std::uint8_t> carries;
};

} // namespace cdem
