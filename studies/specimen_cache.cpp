#include "specimen_cache.hpp"

#include "config/keys.hpp"

#include <utility>

namespace cdem::study {

std::string specimen_key(const RunSettings& s) {
    const RunSettings d = config::defaults();
    RunSettings k = s;
    k.solver = d.solver;
    k.boundary = d.boundary;
    k.loading = d.loading;
    k.stress = d.stress;
    k.calibration = d.calibration;
    k.contact = d.contact;
    k.failure = d.failure;
    k.test_case = d.test_case;
    const std::string beam = k.interface.beam;
    k.interface = d.interface;
    k.interface.beam = beam;
    return config::to_toml(k, false);
}

namespace {

// What a specimen holds, roughly: the per-disk and per-bond arrays.
std::size_t estimated_bytes(const Specimen& s) {
    return s.particles.size() * 160 + s.bonds.size() * 140 + 4096;
}

} // namespace

SpecimenCache::SpecimenCache(std::size_t bytes) : budget_(bytes) {}

void SpecimenCache::make_room() {
    // the oldest first, keeping the two most recent whatever their size
    while (used_ > budget_ && recent_.size() > 2) {
        const auto e = entries_.find(recent_.back());
        used_ -= e->second.bytes;
        entries_.erase(e);
        recent_.pop_back();
    }
}

Specimen SpecimenCache::get(const RunSettings& s) {
    const std::string key = specimen_key(s);
    std::promise<std::shared_ptr<const Specimen>> promise;
    Shared shared;
    bool build = false;
    {
        const std::lock_guard guard(lock_);
        auto it = entries_.find(key);
        if (it != entries_.end()) {
            recent_.splice(recent_.begin(), recent_, it->second.recent);
            shared = it->second.specimen;
        } else {
            shared = promise.get_future().share();
            recent_.push_front(key);
            entries_.emplace(key, Entry{shared, recent_.begin(), 0});
            build = true;
        }
    }
    if (build) {
        try {
            auto specimen = std::make_shared<const Specimen>(build_specimen(s));
            const std::size_t bytes = estimated_bytes(*specimen);
            promise.set_value(std::move(specimen));
            const std::lock_guard guard(lock_);
            if (auto it = entries_.find(key); it != entries_.end()) {
                it->second.bytes = bytes;
                used_ += bytes;
                make_room();
            }
        } catch (...) {
            promise.set_exception(std::current_exception());
        }
    }
    return *shared.get();
}

} // namespace cdem::study
