// Several doubles per register for the hot loops (core/beam_lanes.hpp, the integration stages of
// core/step.cpp, the contact list's check): GCC's vector extension, which GCC and Clang compile to
// SSE2 on x86-64 for two lanes (the baseline of every x86-64 CPU) and to element-wise code on other
// targets.
//
// Lane arithmetic is IEEE arithmetic: add, subtract, multiply, divide and square root are
// correctly rounded whatever the instruction set, and -ffp-contract=off forbids fused multiply-
// adds, so a loop written with these types gives the bits of the same loop written with doubles
// as long as it performs the same operations in the same order on each lane. That is why the
// wider path below may be chosen at run time without making results depend on the CPU: on x86-64
// CPUs with AVX2 the loops run four lanes (256-bit registers, functions compiled with
// target("avx2") — AVX2 without FMA), elsewhere two; both give the same bits, which
// tests/test_beam.cpp and tests/test_step.cpp check by running both widths.
#pragma once

#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
// Optimised code only: at -O0 GCC ignores gnu::flatten, the four-lane helpers stay out-of-line
// calls from the target("avx2") functions, and a 256-bit vector passed between code compiled
// with and without AVX breaks the ABI (garbage results, not a crash). Unoptimised code
// therefore runs the two-lane path, which gives the same bits. (The sanitizer preset compiles
// the libraries at -O1, with the four-lane path, and the test files at -O0, without it.)
// GCC only: Clang checks a template's calls of the target("avx2") helpers before inlining it
// into a target("avx2") function, and refuses them as ABI changes; under Clang (the fuzz build)
// every loop runs the two-lane path, the same bits.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__OPTIMIZE__)
#include <immintrin.h>
#define CDEM_LANES_AVX2 1 // a four-lane path compiled with target("avx2"), chosen at run time
#endif

// The four-lane helpers return 256-bit vectors from functions compiled without AVX, which GCC
// flags as an ABI change (-Wpsabi); they are inline and only ever inlined into functions compiled
// with target("avx2"), so no call crosses that boundary.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

namespace cdem {

namespace lanes {

using f64x2 = double __attribute__((vector_size(16)));
using f64x4 = double __attribute__((vector_size(32)));

// The type of a comparison of two V: per lane all ones (true) or all zeros.
template <class V>
using mask_of = decltype(V{} < V{});
template <class V>
inline constexpr std::size_t width = sizeof(V) / sizeof(double);

template <class V>
inline V load(const double* p) {
    V v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
template <class V>
inline void store(double* p, V v) {
    std::memcpy(p, &v, sizeof v);
}
// Correctly rounded per lane, as std::sqrt.
inline f64x2 sqrt(f64x2 v) {
#if defined(__SSE2__)
    return reinterpret_cast<f64x2>(_mm_sqrt_pd(reinterpret_cast<__m128d>(v)));
#else
    return f64x2{std::sqrt(v[0]), std::sqrt(v[1])};
#endif
}
#if defined(CDEM_LANES_AVX2)
[[gnu::target("avx2")]] inline f64x4 sqrt(f64x4 v) {
    return reinterpret_cast<f64x4>(_mm256_sqrt_pd(reinterpret_cast<__m256d>(v)));
}
#endif
// |v| per lane: the sign bit cleared, as std::abs.
template <class V>
inline V abs(V v) {
    return reinterpret_cast<V>(reinterpret_cast<mask_of<V>>(v) & 0x7fffffffffffffffLL);
}
// m ? a : b per lane.
template <class V>
inline V select(mask_of<V> m, V a, V b) {
    using M = mask_of<V>;
    return reinterpret_cast<V>((reinterpret_cast<M>(a) & m) | (reinterpret_cast<M>(b) & ~m));
}
// b > a ? b : a per lane: the larger, a when b is NaN (std::max(a, b)'s rule).
template <class V>
inline V max(V a, V b) {
    return select<V>(b > a, b, a);
}
#if defined(__SSE2__)
// One maxpd, whose rule this is (it returns its second operand unless the first is larger).
template <>
inline f64x2 max(f64x2 a, f64x2 b) {
    return reinterpret_cast<f64x2>(
        _mm_max_pd(reinterpret_cast<__m128d>(b), reinterpret_cast<__m128d>(a)));
}
#endif
// Lane q set where flags[q] & bit (a Particles::held byte per lane).
template <class V>
inline mask_of<V> flagged(const std::uint8_t* flags, std::uint8_t bit) {
    mask_of<V> m;
    for (std::size_t q = 0; q < width<V>; ++q)
        m[q] = (flags[q] & bit) ? -1 : 0;
    return m;
}
// Whether every lane of m is set (a bitwise reduction: no branch per lane).
template <class M>
inline bool all(M m) {
    auto out = m[0];
    for (std::size_t q = 1; q < sizeof(M) / sizeof(m[0]); ++q)
        out &= m[q];
    return out != 0;
}

// The width of the loops that have both paths: 4 where the CPU has AVX2 (and CDEM_LANES_AVX2 is
// built), else 2. set_width(2) or set_width(4) forces one (tests, benchmarks; 4 only where
// available), set_width(0) restores the automatic choice. Results do not depend on it.
// Defined in lanes.cpp, not inline: CDEM_LANES_AVX2 follows the optimisation level, which may
// differ between the library and a file that includes this header (the sanitizer build compiles
// the tests at -O0), and the library's own answer is the one that must hold for its loops.
bool avx2_available();
int width_in_use();
void set_width(int w);

} // namespace lanes

} // namespace cdem

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
