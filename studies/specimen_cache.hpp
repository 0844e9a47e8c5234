// The specimens of a study's realisations, built once and shared. Two variants of a case on the
// same packings (paired_variants: a weak and a strong interface), and a cross-check's companion
// and its parent, differ in the loading or the interface law only: their specimens — packing,
// fibre layout, bonds — are the same bytes, and the Lubachevsky–Stillinger packing is most of a
// quasi-static realisation's time. The cache memoises build_specimen, a pure function of the
// settings, so no result changes: a realisation stays a pure function of (cell, id).
//
// The key is the settings with every section build_specimen does not read set to the defaults
// (specimen_key): solver, boundary, loading, stress, calibration, contact, failure, case, and
// the interface law (strength, fracture energy, mode mixity, softening, break damage) but its
// beam rule. tests/test_specimen_cache.cpp checks that those sections change no specimen.
#pragma once

#include "core/settings.hpp"
#include "core/specimen.hpp"

#include <cstddef>
#include <future>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace cdem::study {

// The resolved TOML of the settings build_specimen reads.
std::string specimen_key(const RunSettings& s);

class SpecimenCache {
  public:
    // Keeps the most recently used specimens within `bytes` (estimated from their disks and
    // bonds), at least two.
    explicit SpecimenCache(std::size_t bytes = std::size_t{512} << 20);

    // A copy of build_specimen(s), built by the first caller of its key while later callers of
    // the same key wait for it; a build that throws throws for every caller of that key.
    Specimen get(const RunSettings& s);

  private:
    using Shared = std::shared_future<std::shared_ptr<const Specimen>>;
    struct Entry {
        Shared specimen;
        std::list<std::string>::iterator recent;
        std::size_t bytes = 0;
    };
    void make_room();

    std::mutex lock_;
    std::list<std::string> recent_; // most recent first
    std::map<std::string, Entry> entries_;
    std::size_t budget_, used_ = 0;
};

} // namespace cdem::study
