#include "parallel.hpp"

#include <algorithm>
#include <atomic>

namespace cdem::parallel {

namespace {
std::atomic<int> thread_count{1};
} // namespace

void set_threads(int n) {
    thread_count.store(std::max(n, 1), std::memory_order_relaxed);
}

int threads() {
    return thread_count.load(std::memory_order_relaxed);
}

} // namespace cdem::parallel
