// Seeds of randomised tests: printed, and taken back from CDEM_TEST_SEED so any failure
// reproduces (`CDEM_TEST_SEED=1234 ctest -R beam`). Boost.Random, never std:: distributions,
// whose algorithms differ between standard libraries.
#pragma once

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/uniform_real_distribution.hpp>

#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <string>

namespace cdem::test {

inline std::uint64_t test_seed(std::uint64_t fallback) {
    std::uint64_t seed = fallback;
    if (const char* env = std::getenv("CDEM_TEST_SEED"))
        seed = std::stoull(env);
    std::cout << "[ seed     ] CDEM_TEST_SEED=" << seed << "\n";
    return seed;
}

class Random {
  public:
    explicit Random(std::uint64_t seed) : engine_(seed) {}
    double uniform(double a, double b) {
        return boost::random::uniform_real_distribution<double>(a, b)(engine_);
    }

  private:
    boost::random::mt19937_64 engine_;
};

} // namespace cdem::test
