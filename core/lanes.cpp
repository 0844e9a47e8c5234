#include "lanes.hpp"

#include <atomic>

namespace cdem::lanes {

namespace {
std::atomic<int> forced_width{0};
} // namespace

bool avx2_available() {
#if defined(CDEM_LANES_AVX2)
    static const bool has = __builtin_cpu_supports("avx2");
    return has;
#else
    return false;
#endif
}

int width_in_use() {
    const int forced = forced_width.load(std::memory_order_relaxed);
    if (forced == 2 || (forced == 4 && avx2_available()))
        return forced;
    return avx2_available() ? 4 : 2;
}

void set_width(int w) {
    forced_width.store(w, std::memory_order_relaxed);
}

} // namespace cdem::lanes
