// Packing by the Lubachevsky–Stillinger algorithm (MODEL.md §2): the pair collision time of
// growing disks (step 4) on cases with known answers and against the quadratic on random inputs;
// the cell-list prediction of the event calendar (step 6) against brute force; the generator's
// output (no overlap, compacity near jamming, realised radius CoV, determinism, stopping rules,
// step 7); and the truncated-normal radii (step 1) against scipy.
#include "core/lanes.hpp"
#include "core/packing.hpp"
#include "core/particles.hpp"
#include "tests/test_seed.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iostream>
#include <limits>
#include <numbers>
#include <vector>

namespace {

using cdem::test::Random;
constexpr double infinity = std::numeric_limits<double>::infinity();
constexpr double pi = std::numbers::pi;

// ---------------------------------------------------------------------------------------------
// pair_collision_time: hand-made cases. Every input and answer below is exact in binary, so the
// answers are compared with EXPECT_DOUBLE_EQ (4 ulp), not a tolerance of the size of a bug.

// Head-on, centres d apart, closing at u, rims growing at g: the gap d − σ closes at u + g, so
// τ = (d − σ)/(u + g) (the quadratic factors as (d − σ − (u + g)τ)(d + σ − (u − g)τ)).
TEST(PairCollisionTime, HeadOnApproachIsTheGapOverTheClosingSpeed) {
    // d = 5, σ = 2, u = 1, g = 0.5: τ = 3/1.5 = 2.
    EXPECT_DOUBLE_EQ(cdem::pair_collision_time(5.0, 0.0, -1.0, 0.0, 2.0, 0.5), 2.0);
    // The same along y and with i and j swapped (r and w both change sign).
    EXPECT_DOUBLE_EQ(cdem::pair_collision_time(0.0, 5.0, 0.0, -1.0, 2.0, 0.5), 2.0);
    EXPECT_DOUBLE_EQ(cdem::pair_collision_time(-5.0, 0.0, 1.0, 0.0, 2.0, 0.5), 2.0);
    // No growth: d = 3, σ = 1, u = 0.5: τ = 2/0.5 = 4.
    EXPECT_DOUBLE_EQ(cdem::pair_collision_time(3.0, 0.0, -0.5, 0.0, 1.0, 0.0), 4.0);
}

// Oblique, no growth: offset h across the line of motion, contact when the along-track distance
// is √(σ² − h²): d = 10, h = 3, σ = 5 gives 10 − 4 = 6 to travel at u = 2, τ = 3.
TEST(PairCollisionTime, ObliqueApproachTravelsToTheContactChord) {
    EXPECT_DOUBLE_EQ(cdem::pair_collision_time(10.0, 3.0, -2.0, 0.0, 5.0, 0.0), 3.0);
}

// A pass with an impact parameter larger than σ: approaching (r·w < 0) but the discriminant is
// negative, so never.
TEST(PairCollisionTime, MissIsNever) {
    // Impact parameter 5 > σ = 1, no growth.
    EXPECT_EQ(cdem::pair_collision_time(-10.0, 5.0, 1.0, 0.0, 1.0, 0.0), infinity);
    // Still a miss with slow growth: closest approach at τ ≈ 10, where σ has grown by 0.1 only.
    EXPECT_EQ(cdem::pair_collision_time(-10.0, 5.0, 1.0, 0.0, 1.0, 0.01), infinity);
}

// At rest, only the growth closes the gap: τ = gap/g (d = 3, σ = 2, g = 0.5: τ = 2), whatever
// the direction of r.
TEST(PairCollisionTime, DisksAtRestTouchThroughGrowthAfterGapOverGrowthSpeed) {
    EXPECT_DOUBLE_EQ(cdem::pair_collision_time(3.0, 0.0, 0.0, 0.0, 2.0, 0.5), 2.0);
    EXPECT_DOUBLE_EQ(cdem::pair_collision_time(0.0, -3.0, 0.0, 0.0, 2.0, 0.5), 2.0);
    // 3-4-5 triangle: d = 5, σ = 1, g = 0.25: τ = 4/0.25 = 16.
    EXPECT_DOUBLE_EQ(cdem::pair_collision_time(3.0, 4.0, 0.0, 0.0, 1.0, 0.25), 16.0);
}

// Receding (b > 0) but slower than the rims grow (a < 0): the gap still closes, and τ is the
// positive root (b + √(b² − ac))/(−a), not 0 and not ∞. Radially: d + uτ = σ + gτ, τ = (d − σ)/(g −
// u); d = 4, σ = 2, g = 1, u = 0.75: b = 1, a = −0.4375, τ = 8.
// Exactly at contact (c = 0) this branch cannot be reached with real inputs: b ≥ 0 there means
// |w| ≥ r̂·w ≥ g, so a ≥ 0 (then τ = ∞, the pair separates). The limit c → 0 of the root is 0.
TEST(PairCollisionTime, RecedingSlowerThanGrowthIsThePositiveRoot) {
    EXPECT_DOUBLE_EQ(cdem::pair_collision_time(4.0, 0.0, 0.75, 0.0, 2.0, 1.0), 8.0);
    // With a sideways component: w = (0.5, 0.5), |w|² = 0.5 < g² = 1, b = 4·0.5 − 2 = 0 exactly
    // (the b = 0 edge of the branch), a = −0.5, c = 12: τ = √(6)/0.5 = 2√6.
    EXPECT_DOUBLE_EQ(cdem::pair_collision_time(4.0, 0.0, 0.5, 0.5, 2.0, 1.0), 2.0 * std::sqrt(6.0));
}

// Overlapping (a rounding error of the event loop, or contact) and approaching: now.
TEST(PairCollisionTime, OverlapOrContactAndApproachingIsNow) {
    EXPECT_EQ(cdem::pair_collision_time(1.5, 0.0, -1.0, 0.0, 2.0, 0.5), 0.0); // overlap
    EXPECT_EQ(cdem::pair_collision_time(2.0, 0.0, -1.0, 0.0, 2.0, 0.5), 0.0); // contact
    // Contact, moving apart at 0.25 < g = 0.5: the rims still close in, so now as well.
    EXPECT_EQ(cdem::pair_collision_time(2.0, 0.0, 0.25, 0.0, 2.0, 0.5), 0.0);
    // Contact at rest, growing.
    EXPECT_EQ(cdem::pair_collision_time(0.0, 2.0, 0.0, 0.0, 2.0, 0.5), 0.0);
}

// Receding faster than the growth (b ≥ 0, a ≥ 0): never, from a gap, from contact (the state a
// collision leaves, MODEL.md §2 step 5) and from an overlap.
TEST(PairCollisionTime, RecedingFasterThanGrowthIsNever) {
    EXPECT_EQ(cdem::pair_collision_time(3.0, 0.0, 1.0, 0.0, 2.0, 0.5), infinity); // gap
    EXPECT_EQ(cdem::pair_collision_time(2.0, 0.0, 1.0, 0.3, 2.0, 0.5), infinity); // contact
    EXPECT_EQ(cdem::pair_collision_time(1.5, 0.0, 1.0, 0.0, 2.0, 0.5), infinity); // overlap
    EXPECT_EQ(cdem::pair_collision_time(3.0, 0.0, 0.0, 1.0, 2.0, 0.0), infinity); // sideways
    EXPECT_EQ(cdem::pair_collision_time(2.0, 0.0, 0.5, 0.0, 2.0, 0.5), infinity); // b = 0, a = 0
}

// ---------------------------------------------------------------------------------------------
// pair_collision_time on random inputs, against the quadratic f(τ) = aτ² + 2bτ + c of MODEL.md §2
// step 4 evaluated in long double (64-bit mantissa) from the same double inputs.

struct Quadratic {
    long double a, b, c;
    [[nodiscard]] long double operator()(long double t) const { return (a * t + 2 * b) * t + c; }
};

Quadratic contact_quadratic(double rx, double ry, double wx, double wy, double sigma, double g) {
    using L = long double;
    return {L(wx) * wx + L(wy) * wy - L(g) * g, L(rx) * wx + L(ry) * wy - L(sigma) * g,
            L(rx) * rx + L(ry) * ry - L(sigma) * sigma};
}

// The answer is the first contact: now if the disks overlap (c ≤ 0) and approach (b < 0), never
// if they overlap and separate, otherwise the smallest positive root of f. With f(0) = c > 0, a
// root τ > 0 is the smallest one exactly when f′(τ) ≤ 0 (for a convex f the smaller root is left
// of the vertex; a concave or linear f has one positive root), so the check is: f(τ) ≈ 0,
// f′(τ) ≲ 0, plus f > 0 sampled on [0, τ) as a second, assumption-free look. τ = ∞ needs f > 0 on
// [0, ∞): a ≥ 0 and, if f decreases at 0, a negative discriminant.
TEST(PairCollisionTime, IsTheFirstContactOnRandomInputs) {
    Random rng(cdem::test::test_seed(20250301));
    using L = long double;
    // Outcome counts: every branch of the function must be exercised, or the test proves little.
    int now = 0, never_overlap = 0, never_gap = 0, convex_root = 0, concave_root = 0, ambiguous = 0;
    constexpr int samples = 400000;
    for (int k = 0; k < samples; ++k) {
        double rx, ry, wx, wy, sigma, g;
        const int kind = k % 4;
        sigma = rng.uniform(0.2, 3.0);
        g = kind == 2 ? 0.0 : rng.uniform(0.0, 0.5);
        if (kind == 1) {
            // Near contact, overlaps of up to 1e-6 σ included: the branches around c = 0.
            const double angle = rng.uniform(0.0, 2.0 * pi);
            const double d = sigma * (1.0 + rng.uniform(-1e-6, 1e-3));
            rx = d * std::cos(angle);
            ry = d * std::sin(angle);
        } else {
            rx = rng.uniform(-4.0, 4.0);
            ry = rng.uniform(-4.0, 4.0);
        }
        if (kind == 3) {
            // Slow relative motion and fast growth: mostly a < 0.
            g = rng.uniform(0.2, 0.5);
            wx = rng.uniform(-0.4, 0.4);
            wy = rng.uniform(-0.4, 0.4);
        } else {
            wx = rng.uniform(-2.0, 2.0);
            wy = rng.uniform(-2.0, 2.0);
        }
        const double tau = cdem::pair_collision_time(rx, ry, wx, wy, sigma, g);
        const Quadratic f = contact_quadratic(rx, ry, wx, wy, sigma, g);
        SCOPED_TRACE(testing::Message()
                     << std::hexfloat << "r = (" << rx << ", " << ry << "), w = (" << wx << ", "
                     << wy << "), sigma = " << sigma << ", g = " << g << ", tau = " << tau);
        ASSERT_FALSE(std::isnan(tau));
        ASSERT_GE(tau, 0.0);
        // The magnitudes of the terms of a, b, c: the double evaluation inside the function is
        // exact to a few ulp of these, so a sign within 1e-12 of them is a coin toss; such
        // inputs are counted and skipped (they are a small fraction, checked below).
        const L ra = L(wx) * wx + L(wy) * wy + L(g) * g;
        const L rb = std::abs(L(rx) * wx) + std::abs(L(ry) * wy) + L(sigma) * g;
        const L rc = L(rx) * rx + L(ry) * ry + L(sigma) * sigma;
        const L disc = f.b * f.b - f.a * f.c;
        if (std::abs(f.c) <= 1e-12L * rc || std::abs(f.b) <= 1e-12L * rb ||
            std::abs(f.a) <= 1e-12L * ra ||
            std::abs(disc) <= 1e-9L * (f.b * f.b + std::abs(f.a * f.c))) {
            ++ambiguous;
            continue;
        }
        if (f.c < 0) {
            // Overlapping: now if approaching, never if separating.
            ASSERT_EQ(tau, f.b < 0 ? 0.0 : infinity);
            ++(f.b < 0 ? now : never_overlap);
            continue;
        }
        ASSERT_GT(tau, 0.0) << "a gap now cannot be a contact now";
        if (tau == infinity) {
            ASSERT_GE(f.a, 0) << "a < 0: the rims outgrow any motion, contact is certain";
            if (f.b < 0) {
                ASSERT_LT(disc, 0) << "approaching with real roots: they touch";
            }
            ++never_gap;
            continue;
        }
        const L t = tau;
        const L size = ra * t * t + 2 * rb * t + rc;
        ASSERT_LE(std::abs(f(t)), 1e-12L * size) << "not a root";
        ASSERT_LE(f.a * t + f.b, 1e-12L * (ra * t + rb)) << "f′(τ) > 0: not the first root";
        for (int m = 0; m < 64; ++m) {
            ASSERT_GT(f(t * m / 64), 0) << "f ≤ 0 at τ·" << m << "/64: an earlier root";
        }
        ++(f.a > 0 ? convex_root : concave_root);
    }
    std::cout << "[ outcomes ] now " << now << ", never (overlap, separating) " << never_overlap
              << ", never (gap) " << never_gap << ", first root (a > 0) " << convex_root
              << ", first root (a < 0) " << concave_root << ", skipped as sign-ambiguous "
              << ambiguous << " of " << samples << "\n";
    for (int count : {now, never_overlap, never_gap, convex_root, concave_root})
        EXPECT_GT(count, 1000);
    EXPECT_LT(ambiguous, samples / 100);
}

// ---------------------------------------------------------------------------------------------
// pair_collision_times, the generator's lanes: bit for bit pair_collision_time at both lane
// widths, on the hand-made cases above and on random inputs of every branch.

// Forces a lane width for one scope.
struct LaneWidth {
    explicit LaneWidth(int w) { cdem::lanes::set_width(w); }
    ~LaneWidth() { cdem::lanes::set_width(0); }
    LaneWidth(const LaneWidth&) = delete;
    LaneWidth& operator=(const LaneWidth&) = delete;
};

TEST(PairCollisionTimes, AreThePairFunctionBitForBitAtBothLaneWidths) {
    Random rng(cdem::test::test_seed(20261221));
    // (rx, ry, wx, wy, radius sum); scale and growth are shared by a call
    std::vector<std::array<double, 5>> pairs = {
        {3.0, 0.0, 0.0, 0.0, 4.0},  {4.0, 0.0, 0.75, 0.0, 4.0}, {4.0, 0.0, 0.5, 0.5, 4.0},
        {1.5, 0.0, -1.0, 0.0, 4.0}, {2.0, 0.0, -1.0, 0.0, 4.0}, {2.0, 0.0, 0.25, 0.0, 4.0},
        {3.0, 0.0, 1.0, 0.0, 4.0},  {2.0, 0.0, 0.5, 0.0, 4.0},  {0.0, 0.0, 0.0, 0.0, 0.0}};
    for (int k = 0; k < 20000; ++k) {
        const double sum = rng.uniform(0.4, 6.0);
        if (k % 2) {
            // near contact at scale 0.5: the branches around c = 0
            const double angle = rng.uniform(0.0, 2.0 * pi);
            const double d = 0.5 * sum * (1.0 + rng.uniform(-1e-6, 1e-3));
            pairs.push_back({d * std::cos(angle), d * std::sin(angle), rng.uniform(-0.4, 0.4),
                             rng.uniform(-0.4, 0.4), sum});
        } else {
            pairs.push_back({rng.uniform(-4.0, 4.0), rng.uniform(-4.0, 4.0), rng.uniform(-2.0, 2.0),
                             rng.uniform(-2.0, 2.0), sum});
        }
    }
    while (pairs.size() % 4)
        pairs.push_back({3.0, 0.0, 0.0, 0.0, 4.0});
    const std::size_t n = pairs.size();
    std::vector<double> rx(n), ry(n), wx(n), wy(n), sum(n);
    for (std::size_t q = 0; q < n; ++q)
        rx[q] = pairs[q][0], ry[q] = pairs[q][1], wx[q] = pairs[q][2], wy[q] = pairs[q][3],
        sum[q] = pairs[q][4];
    int branches[4] = {}; // now, never, approaching root, receding root
    for (const double growth : {0.125, 0.3, 0.0}) {
        const double scale = 0.5;
        std::vector<double> expected(n);
        for (std::size_t q = 0; q < n; ++q) {
            expected[q] = cdem::pair_collision_time(rx[q], ry[q], wx[q], wy[q], scale * sum[q],
                                                    growth * sum[q]);
            const double b = rx[q] * wx[q] + ry[q] * wy[q] - scale * sum[q] * growth * sum[q];
            ++branches[expected[q] == 0.0 ? 0 : expected[q] == infinity ? 1 : b < 0.0 ? 2 : 3];
        }
        for (const int width : {2, 4}) {
            if (width == 4 && !cdem::lanes::avx2_available())
                continue;
            LaneWidth forced(width);
            std::vector<double> tau(n, -1.0);
            cdem::PairLanes lanes{rx.data(), ry.data(),  wx.data(),
                                  wy.data(), sum.data(), tau.data()};
            cdem::pair_collision_times(lanes, scale, growth, n);
            for (std::size_t q = 0; q < n; ++q)
                ASSERT_EQ(std::memcmp(&tau[q], &expected[q], sizeof(double)), 0)
                    << std::hexfloat << "width " << width << ", growth " << growth << ", pair " << q
                    << ": r = (" << rx[q] << ", " << ry[q] << "), w = (" << wx[q] << ", " << wy[q]
                    << "), radius sum " << sum[q] << ": " << tau[q] << " vs " << expected[q];
        }
    }
    // every branch exercised, or the comparison proves little
    for (const int count : branches)
        EXPECT_GT(count, 100);
}

// ---------------------------------------------------------------------------------------------
// next_collision (the generator's cell lists and per-disk predictions) against brute force over
// all pairs and walls, on random states: 2 to 300 disks placed without overlap at the current
// scale, random velocities, scale in [0.3, 0.95], growth in [0, 0.1].

// n uniform in [2, max_disks]; the current area fraction uniform in [fraction_lo, fraction_hi].
cdem::HardDisks random_state(Random& rng, std::size_t max_disks, double fraction_lo,
                             double fraction_hi) {
    cdem::HardDisks h;
    const auto n =
        std::min(max_disks,
                 static_cast<std::size_t>(rng.uniform(2.0, static_cast<double>(max_disks) + 1.0)));
    h.scale = rng.uniform(0.3, 0.95);
    h.growth = rng.uniform(0.0, 0.1);
    double area = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
        h.radius.push_back(rng.uniform(0.4, 1.6));
        area += pi * h.scale * h.scale * h.radius.back() * h.radius.back();
    }
    // Below random sequential addition's jamming (≈ 0.55); lowered when the placement fails (a
    // few large disks in a small box).
    double fraction = rng.uniform(fraction_lo, fraction_hi);
    const double aspect = rng.uniform(0.5, 2.0);
    for (;;) {
        h.width = std::sqrt(area / fraction * aspect);
        h.height = area / fraction / h.width;
        h.x.clear();
        h.y.clear();
        bool placed = true;
        for (std::size_t i = 0; i < n && placed; ++i) {
            const double ri = h.scale * h.radius[i];
            placed = false;
            for (int attempt = 0;
                 attempt < 10000 && !placed && h.width > 2 * ri && h.height > 2 * ri; ++attempt) {
                const double x = rng.uniform(ri, h.width - ri), y = rng.uniform(ri, h.height - ri);
                placed = true;
                for (std::size_t j = 0; j < i && placed; ++j) {
                    const double reach = h.scale * (h.radius[i] + h.radius[j]);
                    placed =
                        (x - h.x[j]) * (x - h.x[j]) + (y - h.y[j]) * (y - h.y[j]) >= reach * reach;
                }
                if (placed) {
                    h.x.push_back(x);
                    h.y.push_back(y);
                }
            }
        }
        if (placed)
            break;
        fraction *= 0.8;
    }
    // Speeds of the order of the thermal speed (one R̄ per unit time), up to 10 times the growth.
    for (std::size_t k = 0; k < n; ++k) {
        h.vx.push_back(rng.uniform(-1.0, 1.0));
        h.vy.push_back(rng.uniform(-1.0, 1.0));
    }
    return h;
}

// Identical pair, and identical time to 1e-12 relative, not bitwise: a disk that crosses a cell
// edge before its event is predicted again from the crossing, from positions advanced by v·t
// (rounded), while the brute force predicts from time 0; the two times then differ by a few ulp
// of the positions over the closing speed. When no disk of the winning event crosses a cell
// before it, both evaluate the same expressions on the same doubles and agree bitwise (the
// generator's predict computes r and w as x_k − x_i with a lag of exactly 0, and the brute force's
// j − i order only flips the signs of r and w, which leaves b exact); most cases must be bitwise.
struct Agreement {
    int compared = 0, disk_disk = 0, bitwise = 0;
    double worst = 0.0; // largest relative difference of the times
};
Agreement compare_on_random_states(Random& rng, int systems, std::size_t max_disks,
                                   double fraction_lo, double fraction_hi) {
    Agreement a;
    for (int k = 0; k < systems; ++k) {
        const cdem::HardDisks h = random_state(rng, max_disks, fraction_lo, fraction_hi);
        const cdem::Collision slow = cdem::next_collision_brute_force(h);
        // The cells are 2 R*_max wide: complete for contacts up to s = 1, where the generator
        // stops (MODEL.md §2 step 7). An event after the scale passed 1 is outside the contract.
        if (h.growth * slow.time > 1.0 - h.scale)
            continue;
        ++a.compared;
        const cdem::Collision fast = cdem::next_collision(h);
        SCOPED_TRACE(testing::Message()
                     << "system " << k << ": " << h.x.size() << " disks, scale " << h.scale
                     << ", growth " << h.growth << ", box " << h.width << " x " << h.height);
        EXPECT_TRUE(std::isfinite(slow.time)) << "a disk in a box always meets a wall";
        EXPECT_EQ(fast.i, slow.i);
        EXPECT_EQ(fast.j, slow.j);
        EXPECT_NEAR(fast.time, slow.time, 1e-12 * slow.time);
        if (testing::Test::HasFailure())
            return a; // the first failing system is the one to read
        a.bitwise += fast.time == slow.time ? 1 : 0;
        a.disk_disk += slow.j >= 0 ? 1 : 0;
        a.worst = std::max(a.worst, std::abs(fast.time - slow.time) / slow.time);
    }
    std::cout << "[ events   ] " << a.compared << " of " << systems
              << " systems have their first event before s = 1: " << a.disk_disk << " disk-disk, "
              << a.compared - a.disk_disk << " wall; times bitwise equal in " << a.bitwise
              << ", largest relative difference " << a.worst << "\n";
    return a;
}

// Dense enough that the first event comes before most disks leave their cell.
TEST(NextCollision, CellListsMatchBruteForce) {
    Random rng(cdem::test::test_seed(20250302));
    constexpr int systems = 600;
    const Agreement a = compare_on_random_states(rng, systems, 300, 0.05, 0.45);
    if (HasFailure())
        return;
    EXPECT_GT(a.compared, systems * 9 / 10);
    EXPECT_GT(a.disk_disk, systems / 2) << "the test must exercise the cell lists";
    EXPECT_GT(a.bitwise, a.compared * 9 / 10);
}

// Few disks in large boxes: long free flights, so that both disks of the first collision often
// cross several cells before it. The generator keeps every disk's cell current through its
// crossing events (MODEL.md §2 step 6); a prediction that looks at a partner's cell at an old
// time misses the collision.
TEST(NextCollision, CellListsMatchBruteForceInDiluteBoxes) {
    Random rng(cdem::test::test_seed(20250309));
    constexpr int systems = 3000;
    const Agreement a = compare_on_random_states(rng, systems, 10, 0.002, 0.02);
    if (HasFailure())
        return;
    EXPECT_GT(a.compared, systems / 2);
    EXPECT_GT(a.disk_disk, systems / 10) << "the test must exercise the cell lists";
}

// The smallest such case, by hand (all values exact): two disks of R* = 1 at scale 0.5 (σ = 1),
// no growth, on the line y = 1 of a 40 × 4 box (cells 2 wide), at x = 3 and 13, closing at
// speed 2. They touch at τ = (10 − 1)/2 = 4.5, at x = 7.5 and 8.5, in cells 3 and 4, having
// both left their first cells (1 and 6, three apart) at τ = 0.5 and 1. Without the collision,
// disk 1 would reach the left wall at τ = 12.5 and disk 0 the right one at 36.5.
TEST(NextCollision, FindsACollisionAfterBothDisksCrossedCells) {
    cdem::HardDisks h;
    h.x = {3.0, 13.0};
    h.y = {1.0, 1.0};
    h.vx = {1.0, -1.0};
    h.vy = {0.0, 0.0};
    h.radius = {1.0, 1.0};
    h.scale = 0.5;
    h.growth = 0.0;
    h.width = 40.0;
    h.height = 4.0;
    const cdem::Collision slow = cdem::next_collision_brute_force(h);
    EXPECT_EQ(slow.time, 4.5);
    EXPECT_EQ(slow.i, 0);
    EXPECT_EQ(slow.j, 1);
    const cdem::Collision fast = cdem::next_collision(h);
    EXPECT_EQ(fast.time, 4.5);
    EXPECT_EQ(fast.i, 0);
    EXPECT_EQ(fast.j, 1);
}

// ---------------------------------------------------------------------------------------------
// generate_packing on a seeded 2000-disk packing.

// scipy 1.10.1: python3 -c "from scipy.stats import truncnorm; print(truncnorm(-2,2).std())"
constexpr double scipy_std_ratio_2 = 0.8796256610342398;
// python3 -c "from scipy.stats import truncnorm; print(truncnorm(-1,1).std())"
constexpr double scipy_std_ratio_1 = 0.5395600937548968;
// python3 -c "from scipy.stats import truncnorm; print(truncnorm(-3,3).std())"
constexpr double scipy_std_ratio_3 = 0.9865783925581086;

cdem::PackingSettings reference_settings(std::uint64_t seed) {
    cdem::PackingSettings s;
    s.disks = 2000;
    s.mean_radius = 1e-3;
    s.radius_cov = 0.3;
    s.truncation = 2.0;
    s.correct_cov = false;
    s.aspect_ratio = 1.0;
    s.target_compacity = 0.85;
    s.growth_rate = 0.03;
    s.rescale_every = 10.0;
    s.jamming_tolerance = 1e-5;
    s.max_collisions_per_disk = 1e5;
    s.seed = static_cast<std::int64_t>(seed);
    return s;
}
constexpr double density = 3950.0, thickness = 1.0;

struct Moments {
    double mean, cov;
};
Moments moments(const std::vector<double>& v) {
    double sum = 0.0, sum2 = 0.0;
    for (double x : v)
        sum += x;
    const double mean = sum / static_cast<double>(v.size());
    for (double x : v)
        sum2 += (x - mean) * (x - mean);
    return {mean, std::sqrt(sum2 / static_cast<double>(v.size() - 1)) / mean};
}

// The smallest gap |x_j − x_i| − (R_i + R_j) over all pairs, and the smallest distance of a rim
// to the box (negative: outside), by brute force.
struct Clearance {
    double pair_gap, wall_gap;
};
Clearance clearance(const cdem::Particles& p, double width, double height) {
    Clearance c{infinity, infinity};
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double r = p.radius[i];
        c.wall_gap =
            std::min({c.wall_gap, p.x[i] - r, width - p.x[i] - r, p.y[i] - r, height - p.y[i] - r});
        for (std::size_t j = i + 1; j < p.size(); ++j)
            c.pair_gap = std::min(c.pair_gap,
                                  std::hypot(p.x[j] - p.x[i], p.y[j] - p.y[i]) - (r + p.radius[j]));
    }
    return c;
}

class ReferencePacking : public testing::Test {
  protected:
    static void SetUpTestSuite() {
        seed_ = cdem::test::test_seed(20250303);
        packing_ = new cdem::Packing(
            cdem::generate_packing(reference_settings(seed_), density, thickness));
        const auto& st = packing_->stats;
        std::cout << "[ packing  ] compacity " << st.compacity << ", scale " << st.final_scale
                  << ", jammed " << st.jammed << ", " << st.collisions << " collisions ("
                  << static_cast<double>(st.collisions) / 2000.0 << " per disk), " << st.events
                  << " events\n";
    }
    static void TearDownTestSuite() {
        delete packing_;
        packing_ = nullptr;
    }
    static std::uint64_t seed_;
    static cdem::Packing* packing_;
};
std::uint64_t ReferencePacking::seed_ = 0;
cdem::Packing* ReferencePacking::packing_ = nullptr;

TEST_F(ReferencePacking, HasNoOverlapAndEveryDiskInTheBox) {
    const cdem::Packing& pk = *packing_;
    ASSERT_EQ(pk.particles.size(), 2000u);
    const Clearance c = clearance(pk.particles, pk.width, pk.height);
    const double r_mean = reference_settings(seed_).mean_radius;
    std::cout << "[ clearance] smallest pair gap " << c.pair_gap / r_mean << " R̄, wall gap "
              << c.wall_gap / r_mean << " R̄\n";
    EXPECT_GE(c.pair_gap, -1e-9 * r_mean);
    EXPECT_GE(c.wall_gap, -1e-9 * r_mean);
    // A jammed packing has contacts: the smallest gap is a rounding error, not a loose packing.
    EXPECT_LE(c.pair_gap, 1e-6 * r_mean);
}

// At growth rate 0.03 a 2000-disk LS packing jams near φ = 0.833, short of the 0.85 target.
TEST_F(ReferencePacking, ReachesACompacityNearJamming) {
    std::cout << "[ compacity] " << packing_->stats.compacity << "\n";
    EXPECT_GE(packing_->stats.compacity, 0.82);
    EXPECT_LE(packing_->stats.compacity, 0.85 * (1.0 + 1e-12));
}

// Truncation at ±2σ lowers the realised CoV to 0.3 · 0.8796 ≈ 0.264 (MODEL.md §2 step 1); the
// standard error of a CoV over 2000 radii is 0.0038 (0.01 is 2.6 of them: with another
// CDEM_TEST_SEED a correct generator fails this about once in 120; sampled with scipy's
// truncnorm), that of the mean 0.006 R̄ (hence 0.03).
TEST_F(ReferencePacking, RealisedRadiusCovIsTheTruncatedNormalValue) {
    const Moments m = moments(packing_->particles.radius);
    std::cout << "[ radii    ] mean " << m.mean << " m, CoV " << m.cov << " (truncated normal "
              << 0.3 * scipy_std_ratio_2 << ")\n";
    EXPECT_NEAR(m.cov, 0.3 * scipy_std_ratio_2, 0.01);
    EXPECT_NEAR(m.mean, packing_->stats.final_scale * 1e-3, 0.03 * 1e-3);
}

TEST_F(ReferencePacking, StatsAreConsistent) {
    const cdem::Packing& pk = *packing_;
    const cdem::PackingStats& st = pk.stats;
    const cdem::PackingSettings s = reference_settings(seed_);
    double area = 0.0;
    for (std::size_t i = 0; i < pk.particles.size(); ++i) {
        const double r = pk.particles.radius[i];
        area += pi * r * r;
        // MODEL.md §1: m = ρ π R² e, matrix phase.
        ASSERT_NEAR(pk.particles.mass[i], density * pi * r * r * thickness,
                    1e-12 * pk.particles.mass[i]);
        ASSERT_EQ(pk.particles.phase[i], cdem::Phase::matrix);
    }
    EXPECT_NEAR(st.compacity, area / (pk.width * pk.height), 1e-12 * st.compacity);
    // The box is sized for the target at s = 1 and all radii scale with s: φ = φ_target s².
    EXPECT_NEAR(st.compacity, s.target_compacity * st.final_scale * st.final_scale,
                1e-9 * st.compacity);
    EXPECT_NEAR(pk.width / pk.height, s.aspect_ratio, 1e-12);
    // Jammed exactly when stopped short of s = 1.
    EXPECT_EQ(st.jammed, st.final_scale < 1.0);
    if (!st.jammed) {
        EXPECT_EQ(st.final_scale, 1.0);
    }
    // 0.85 is beyond jamming at this growth rate (see above): the jamming test must stop the run,
    // well before the collision cap.
    EXPECT_TRUE(st.jammed);
    EXPECT_GT(st.final_scale, 0.5); // it grew from s0 = 0.5
    EXPECT_GT(st.collisions, 0);
    EXPECT_LE(st.collisions, st.events);
    EXPECT_LT(st.collisions, static_cast<std::int64_t>(s.max_collisions_per_disk * 2000));
    EXPECT_EQ(st.sigma_parameter, s.radius_cov); // correct_cov off
}

// Positions, radii, box and statistics of two packings, byte for byte.
void expect_same_packing(const cdem::Packing& again, const cdem::Packing& reference) {
    const auto& a = reference.particles;
    const auto& b = again.particles;
    ASSERT_EQ(a.size(), b.size());
    const std::size_t bytes = a.size() * sizeof(double);
    EXPECT_EQ(std::memcmp(a.x.data(), b.x.data(), bytes), 0);
    EXPECT_EQ(std::memcmp(a.y.data(), b.y.data(), bytes), 0);
    EXPECT_EQ(std::memcmp(a.radius.data(), b.radius.data(), bytes), 0);
    EXPECT_EQ(again.width, reference.width);
    EXPECT_EQ(again.height, reference.height);
    EXPECT_EQ(again.stats.collisions, reference.stats.collisions);
    EXPECT_EQ(again.stats.events, reference.stats.events);
    EXPECT_EQ(again.stats.compacity, reference.stats.compacity);
}

TEST_F(ReferencePacking, SameSeedGivesIdenticalBytes) {
    expect_same_packing(cdem::generate_packing(reference_settings(seed_), density, thickness),
                        *packing_);
}

// The neighbour scan runs on lanes; the packing must not depend on their width.
TEST_F(ReferencePacking, IsTheSameBytesAtBothLaneWidths) {
    if (!cdem::lanes::avx2_available())
        GTEST_SKIP() << "no AVX2: one lane width only";
    LaneWidth forced(cdem::lanes::width_in_use() == 4 ? 2 : 4);
    expect_same_packing(cdem::generate_packing(reference_settings(seed_), density, thickness),
                        *packing_);
}

TEST_F(ReferencePacking, DifferentSeedGivesADifferentPacking) {
    const cdem::Packing other =
        cdem::generate_packing(reference_settings(seed_ + 1), density, thickness);
    const auto& a = packing_->particles;
    const auto& b = other.particles;
    ASSERT_EQ(a.size(), b.size());
    const std::size_t bytes = a.size() * sizeof(double);
    EXPECT_NE(std::memcmp(a.x.data(), b.x.data(), bytes), 0);
    EXPECT_NE(std::memcmp(a.y.data(), b.y.data(), bytes), 0);
    // Radii come from their own stream: different too, not only reordered positions.
    std::vector<double> ra = a.radius, rb = b.radius;
    std::sort(ra.begin(), ra.end());
    std::sort(rb.begin(), rb.end());
    EXPECT_NE(ra, rb);
}

// The safety net of MODEL.md §2 step 7: a cap below the first velocity rescaling (where the
// jamming test runs) stops the run at exactly the cap, marked jammed, short of s = 1, and
// without overlaps.
TEST(GeneratePacking, CollisionCapStopsTheRunAndMarksItJammed) {
    cdem::PackingSettings s = reference_settings(cdem::test::test_seed(20250304));
    s.disks = 500;
    s.max_collisions_per_disk = 2.0; // < rescale_every = 10
    const cdem::Packing pk = cdem::generate_packing(s, density, thickness);
    EXPECT_TRUE(pk.stats.jammed);
    EXPECT_EQ(pk.stats.collisions, 1000);
    EXPECT_LT(pk.stats.final_scale, 1.0);
    EXPECT_LT(pk.stats.compacity, s.target_compacity);
    EXPECT_NEAR(pk.stats.compacity,
                s.target_compacity * pk.stats.final_scale * pk.stats.final_scale,
                1e-9 * pk.stats.compacity);
    const Clearance c = clearance(pk.particles, pk.width, pk.height);
    EXPECT_GE(c.pair_gap, -1e-9 * s.mean_radius);
    EXPECT_GE(c.wall_gap, -1e-9 * s.mean_radius);
}

// A target well below jamming is reached: the run ends at s = 1 exactly, not jammed, with the
// target compacity (the box was sized for it) and no overlap.
TEST(GeneratePacking, ReachesATargetBelowJammingExactly) {
    cdem::PackingSettings s = reference_settings(cdem::test::test_seed(20250310));
    s.disks = 500;
    s.target_compacity = 0.6;
    const cdem::Packing pk = cdem::generate_packing(s, density, thickness);
    EXPECT_FALSE(pk.stats.jammed);
    EXPECT_EQ(pk.stats.final_scale, 1.0);
    EXPECT_NEAR(pk.stats.compacity, 0.6, 1e-12);
    EXPECT_LT(pk.stats.collisions, static_cast<std::int64_t>(s.max_collisions_per_disk * 500));
    const Clearance c = clearance(pk.particles, pk.width, pk.height);
    EXPECT_GE(c.pair_gap, -1e-9 * s.mean_radius);
    EXPECT_GE(c.wall_gap, -1e-9 * s.mean_radius);
}

// ---------------------------------------------------------------------------------------------
// draw_radii and the truncated normal (MODEL.md §2 step 1).

TEST(TruncatedNormal, StdRatioMatchesScipy) {
    EXPECT_NEAR(cdem::truncated_normal_std_ratio(1.0), scipy_std_ratio_1, 1e-13);
    EXPECT_NEAR(cdem::truncated_normal_std_ratio(2.0), scipy_std_ratio_2, 1e-13);
    EXPECT_NEAR(cdem::truncated_normal_std_ratio(3.0), scipy_std_ratio_3, 1e-13);
}

cdem::PackingSettings radii_settings(std::uint64_t seed, bool correct_cov) {
    cdem::PackingSettings s = reference_settings(seed);
    s.disks = 20000;
    s.correct_cov = correct_cov;
    return s;
}

// Radii are in units of R̄: 1 + σ z with |z| ≤ 2. The extremes must also come close to the
// bounds (about 250 of 2e4 draws have 1.9 < |z| ≤ 2), so a narrower truncation fails too.
TEST(DrawRadii, StayWithinTheTruncationAndFillIt) {
    const std::uint64_t seed = cdem::test::test_seed(20250305);
    for (const bool correct : {false, true}) {
        const double sigma = correct ? 0.3 / scipy_std_ratio_2 : 0.3;
        const std::vector<double> r = cdem::draw_radii(radii_settings(seed, correct));
        SCOPED_TRACE(testing::Message() << "correct_cov " << correct << ", sigma " << sigma);
        ASSERT_EQ(r.size(), 20000u);
        const auto [lo, hi] = std::minmax_element(r.begin(), r.end());
        EXPECT_GE(*lo, 1.0 - 2.0 * sigma);
        EXPECT_LE(*hi, 1.0 + 2.0 * sigma);
        EXPECT_LT(*lo, 1.0 - 1.9 * sigma);
        EXPECT_GT(*hi, 1.0 + 1.9 * sigma);
        EXPECT_NEAR(moments(r).mean, 1.0, 0.01);
    }
}

// The standard error of the CoV of 2e4 draws is about 0.0015: ±0.01 is a wide margin for a
// correct implementation and narrow against the uncorrected 0.264.
TEST(DrawRadii, CorrectedCovHitsTheTarget) {
    const std::vector<double> r =
        cdem::draw_radii(radii_settings(cdem::test::test_seed(20250306), true));
    const double cov = moments(r).cov;
    std::cout << "[ CoV      ] corrected " << cov << "\n";
    EXPECT_NEAR(cov, 0.30, 0.01);
}

TEST(DrawRadii, UncorrectedCovIsTheTruncatedValue) {
    const std::vector<double> r =
        cdem::draw_radii(radii_settings(cdem::test::test_seed(20250307), false));
    const double cov = moments(r).cov;
    std::cout << "[ CoV      ] uncorrected " << cov << " (expected " << 0.3 * scipy_std_ratio_2
              << ")\n";
    EXPECT_NEAR(cov, 0.3 * scipy_std_ratio_2, 0.01);
}

TEST(DrawRadii, DependOnTheSeedOnly) {
    const std::uint64_t seed = cdem::test::test_seed(20250308);
    EXPECT_EQ(cdem::draw_radii(radii_settings(seed, false)),
              cdem::draw_radii(radii_settings(seed, false)));
    EXPECT_NE(cdem::draw_radii(radii_settings(seed, false)),
              cdem::draw_radii(radii_settings(seed + 1, false)));
}

} // namespace
