// Whole-state consistency checks of a model (the state-checking mode: `cdem run --check-state`,
// `cdem study --check-state`, and on by default in builds with CDEM_CHECK_STATE, the sanitizer
// preset's). A check reads the state and never changes it, so a run gives the same bytes with
// checks on or off; a violation stops the run with a StateError naming the step and what is
// wrong, which a study records as the realisation's error.
//
// What holds at the end of every step (MODEL.md §2–§7):
// - every per-disk and per-bond array has the size of its store;
// - positions, rotations, velocities, spins, forces and torques are finite; radii, masses and
//   inertias finite and positive;
// - bond endpoints are two distinct disks of the store, i < j; L0, S, I and E_μ finite and
//   positive; D ∈ [0, 1] (0 for families other than the interface), κ and the dissipated
//   energy finite and non-negative; states and families are enumerators;
// - a disk RDEF failed holds no intact bond (MODEL.md §7: its bonds break with it);
// - no force goes through a broken bond: the beam and interface forces recomputed at the
//   current positions from the intact bonds alone equal those recomputed from the whole store
//   (the kernels must skip broken bonds), to rounding.
#pragma once

#include "model.hpp"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace cdem {

class StateError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

// The violations found (at most `limit`, each a sentence naming the disk or bond and the
// value); empty when the state is consistent. `failed`: per-disk RDEF flags, or empty.
std::vector<std::string> check_state(const Model& m, const std::vector<std::uint8_t>& failed = {},
                                     std::size_t limit = 8);

// check_state, throwing a StateError "state check failed at step N (t = …): …" on a violation.
void require_consistent_state(const Model& m, const std::vector<std::uint8_t>& failed = {});

} // namespace cdem
