// Specimen geometry and fibre layouts (MODEL.md §8): every layout keeps its gaps (checked over all
// pairs, by brute force, against the cell grid of the generator), reaches its target V_f, is a
// pure function of (settings, box, seed) drawn from the fibre_layout stream alone, and fails with
// a LayoutError naming the numbers when the target cannot be reached; disks get their phase from
// the circles, holes remove exactly the disks whose centres fall in them.
#include "core/geometry.hpp"
#include "core/particles.hpp"
#include "core/seeds.hpp"
#include "tests/test_seed.hpp"

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/uniform_real_distribution.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <future>
#include <iostream>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace {

using cdem::Box;
using cdem::Circle;
using cdem::FibreLayout;
using cdem::FibreLayoutSettings;
using cdem::LayoutError;
using cdem::Particles;
using cdem::Phase;
using cdem::test::Random;
constexpr double pi = std::numbers::pi;
constexpr double inf = std::numeric_limits<double>::infinity();

// Gaps are compared with a rounding allowance of 1e-12 fibre radii: the brute force below uses
// std::hypot, the generator sqrt(dx² + dy²), and arrays place centres by multiplication.
constexpr double rounding = 1e-12;

double brute_min_gap(const std::vector<Circle>& c) {
    double best = inf;
    for (std::size_t a = 0; a < c.size(); ++a)
        for (std::size_t b = a + 1; b < c.size(); ++b)
            best = std::min(best, std::hypot(c[b].x - c[a].x, c[b].y - c[a].y) - c[a].radius -
                                      c[b].radius);
    return best;
}

double brute_min_edge_gap(const std::vector<Circle>& c, const Box& box) {
    double best = inf;
    for (const auto& f : c)
        best = std::min({best, f.x - f.radius - box.xmin, box.xmax - f.x - f.radius,
                         f.y - f.radius - box.ymin, box.ymax - f.y - f.radius});
    return best;
}

// Gaps over all pairs and to all four edges, the reported statistics, the radius of every circle.
void expect_valid(const FibreLayout& layout, const FibreLayoutSettings& s, const Box& box) {
    const double tol = rounding * s.radius;
    const double gap = brute_min_gap(layout.fibres), edge = brute_min_edge_gap(layout.fibres, box);
    EXPECT_GE(gap, s.min_gap - tol) << s.arrangement << ", " << layout.fibres.size() << " fibres";
    EXPECT_GE(edge, s.edge_gap - tol) << s.arrangement << ", " << layout.fibres.size() << " fibres";
    if (layout.fibres.size() >= 2) {
        EXPECT_NEAR(layout.min_gap, gap, tol);
    } else {
        EXPECT_EQ(layout.min_gap, inf);
    }
    if (layout.fibres.empty()) {
        EXPECT_EQ(layout.min_edge_gap, inf);
    } else {
        EXPECT_NEAR(layout.min_edge_gap, edge, tol);
    }
    double area = 0.0;
    for (const auto& f : layout.fibres) {
        EXPECT_EQ(f.radius, s.radius);
        area += pi * f.radius * f.radius;
    }
    EXPECT_NEAR(layout.fraction_of_box, area / (box.width() * box.height()), 1e-14);
}

void expect_identical(const FibreLayout& a, const FibreLayout& b) {
    ASSERT_EQ(a.fibres.size(), b.fibres.size());
    for (std::size_t k = 0; k < a.fibres.size(); ++k) {
        ASSERT_EQ(a.fibres[k].x, b.fibres[k].x) << "fibre " << k;
        ASSERT_EQ(a.fibres[k].y, b.fibres[k].y) << "fibre " << k;
        ASSERT_EQ(a.fibres[k].radius, b.fibres[k].radius) << "fibre " << k;
    }
    EXPECT_EQ(a.fraction_of_box, b.fraction_of_box);
    EXPECT_EQ(a.min_gap, b.min_gap);
    EXPECT_EQ(a.min_edge_gap, b.min_edge_gap);
}

FibreLayoutSettings random_settings(double vf, double gap, double edge, double r = 1.0,
                                    std::int64_t attempts = 1'000'000) {
    return {"random", r, vf, gap * r, edge * r, 0.0, attempts};
}

FibreLayoutSettings array_settings(const char* arrangement, double vf, double gap, double edge,
                                   double jitter = 0.0, double r = 1.0) {
    return {arrangement, r, vf, gap * r, edge * r, jitter * r, 1};
}

// Runs f on a thread of its own; when it has not returned within `limit` seconds the test binary
// stops at once (a hung call cannot be cancelled), so "bounded time" fails fast rather than at
// ctest's timeout.
template <class F>
auto within_seconds(double limit, F f) {
    auto result = std::async(std::launch::async, std::move(f));
    if (result.wait_for(std::chrono::duration<double>(limit)) != std::future_status::ready) {
        std::cerr << "FAILED: did not return within " << limit << " s\n" << std::flush;
        std::_Exit(1);
    }
    return result.get();
}

std::string message_of(const FibreLayoutSettings& s, const Box& box, std::uint64_t seed) {
    try {
        cdem::generate_fibre_layout(s, box, seed);
    } catch (const LayoutError& e) {
        return e.what();
    }
    ADD_FAILURE() << "no LayoutError for " << s.arrangement << " V_f " << s.volume_fraction;
    return {};
}

// --- random sequential addition --------------------------------------------------------------

// The tolerance on V_f: RSA places whole circles and rounds the count to the nearest integer, so
// the realised V_f is the target to within half a circle's area (π r² / 2 over the box area).
TEST(RandomLayout, KeepsGapsAndReachesTheTargetWithinHalfACircle) {
    const auto seed = cdem::test::test_seed(20240701);
    struct Case {
        double vf, gap, edge, r;
        Box box;
    };
    const std::vector<Case> cases = {
        {0.40, 0.1, 0.05, 1.0, {0.0, 0.0, 30.0, 30.0}},     // the dense preset
        {0.10, 1.0, 0.5, 1.0, {0.0, 0.0, 30.0, 30.0}},      // the dilute preset
        {0.45, 0.02, 0.0, 0.5, {-7.0, 3.0, 13.0, 13.0}},    // near saturation, off-origin box
        {0.30, 0.3, 1.0, 2e-3, {0.0, 0.0, 0.1, 0.05}},      // SI-sized, wide edge gap
        {0.20, 0.0, 0.0, 1.0, {0.0, 0.0, 8.0, 60.0}},       // tall strip, touching allowed
        {0.08, 2.5, 0.2, 1.0, {100.0, 100.0, 160.0, 140.0}} // gap larger than the radius
    };
    for (const auto& c : cases)
        for (std::uint64_t k = 0; k < 5; ++k) {
            const auto s = random_settings(c.vf, c.gap, c.edge, c.r);
            const auto layout = cdem::generate_fibre_layout(s, c.box, seed + k);
            const double area = c.box.width() * c.box.height(), circle = pi * c.r * c.r;
            SCOPED_TRACE("V_f " + std::to_string(c.vf) + ", seed " + std::to_string(seed + k));
            EXPECT_EQ(static_cast<std::int64_t>(layout.fibres.size()),
                      std::llround(c.vf * area / circle));
            EXPECT_LE(std::abs(layout.fraction_of_box - c.vf), 0.5 * circle / area + 1e-14);
            expect_valid(layout, s, c.box);
        }
}

// Hundreds of fibres stay fast with the cell grid (a brute-force RSA would take ~n² · attempts).
TEST(RandomLayout, HundredsOfFibresInWellUnderASecond) {
    const auto seed = cdem::test::test_seed(20240702);
    const auto s = random_settings(0.40, 0.1, 0.05);
    const Box box{0.0, 0.0, 60.0, 60.0}; // 458 fibres
    const auto t0 = std::chrono::steady_clock::now();
    const auto layout = cdem::generate_fibre_layout(s, box, seed);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(layout.fibres.size(), 458U);
    EXPECT_LT(seconds, 1.0);
    expect_valid(layout, s, box);
}

TEST(RandomLayout, SameSeedSameBitsOtherSeedOtherLayout) {
    const auto seed = cdem::test::test_seed(20240703);
    const auto s = random_settings(0.35, 0.2, 0.1);
    const Box box{0.0, 0.0, 25.0, 20.0};
    const auto a = cdem::generate_fibre_layout(s, box, seed);
    expect_identical(a, cdem::generate_fibre_layout(s, box, seed));
    const auto b = cdem::generate_fibre_layout(s, box, seed + 1);
    ASSERT_EQ(a.fibres.size(), b.fibres.size());
    std::size_t same = 0;
    for (std::size_t k = 0; k < a.fibres.size(); ++k)
        same += a.fibres[k].x == b.fibres[k].x && a.fibres[k].y == b.fibres[k].y;
    EXPECT_EQ(same, 0U);
}

// The layout draws from seeds::derive(seed, fibre_layout) and nothing else: its first fibre is
// the first two uniform draws of that stream over the centre region, which other named streams
// of the same base seed do not reproduce.
TEST(RandomLayout, DrawsFromTheFibreLayoutStreamAlone) {
    const auto seed = cdem::test::test_seed(20240704);
    const auto s = random_settings(0.2, 0.5, 0.25);
    const Box box{-5.0, 2.0, 15.0, 12.0};
    const double m = s.radius + s.edge_gap;
    auto first_draw = [&](std::string_view stream) {
        boost::random::mt19937_64 engine(cdem::seeds::derive(seed, stream));
        const double x =
            boost::random::uniform_real_distribution<double>(box.xmin + m, box.xmax - m)(engine);
        const double y =
            boost::random::uniform_real_distribution<double>(box.ymin + m, box.ymax - m)(engine);
        return std::pair{x, y};
    };
    const auto layout = cdem::generate_fibre_layout(s, box, seed);
    ASSERT_FALSE(layout.fibres.empty());
    const auto [x, y] = first_draw(cdem::seeds::fibre_layout);
    EXPECT_EQ(layout.fibres[0].x, x);
    EXPECT_EQ(layout.fibres[0].y, y);
    for (const auto other : {cdem::seeds::packing_radii, cdem::seeds::packing_positions,
                             cdem::seeds::packing_velocities}) {
        EXPECT_NE(cdem::seeds::derive(seed, other),
                  cdem::seeds::derive(seed, cdem::seeds::fibre_layout));
        EXPECT_NE(first_draw(other).first, layout.fibres[0].x) << other;
    }
    // Nor is it the raw base seed.
    boost::random::mt19937_64 raw(seed);
    EXPECT_NE(boost::random::uniform_real_distribution<double>(box.xmin + m, box.xmax - m)(raw),
              layout.fibres[0].x);
}

// Beyond the hexagonal close-packing bound of the effective disks (radius r + gap/2, Fejes Tóth):
// refused before a single attempt, with the numbers.
TEST(RandomLayout, ImpossibleTargetRefusedUpFrontWithTheNumbers) {
    const Box box{0.0, 0.0, 20.0, 20.0};
    // 10⁷ attempts would take seconds: the refusal comes before any.
    const auto s = random_settings(0.95, 0.0, 0.0, 1.0, 10'000'000);
    const auto message = within_seconds(0.5, [&] { return message_of(s, box, 1); });
    EXPECT_NE(message.find("target V_f = 0.95"), std::string::npos) << message;
    EXPECT_NE(message.find("needs 121 fibres"), std::string::npos) << message; // 0.95·400/π
    EXPECT_NE(message.find("more than 115"), std::string::npos) << message;    // 400/(2√3)
    // A gap lowers the bound: at V_f = 0.6 (76 fibres) with gap 0.8, the effective radius 1.4
    // leaves room for 63 disks at most.
    const auto gapped = random_settings(0.60, 0.8, 0.0, 1.0, 1);
    const auto m2 = message_of(gapped, box, 1);
    EXPECT_NE(m2.find("needs 76 fibres"), std::string::npos) << m2;
    EXPECT_NE(m2.find("effective radius r + min_gap/2 = 1.4 holds more than 63"), std::string::npos)
        << m2;
}

// Between RSA's saturation (0.547) and close packing: refused before the first draw, whatever
// max_attempts (check_layout_feasible), saying why.
TEST(RandomLayout, TargetAboveSaturationIsRefusedUpFront) {
    const Box box{0.0, 0.0, 20.0, 20.0};
    const auto s = random_settings(0.70, 0.0, 0.0, 1.0, 1'000'000'000);
    const auto message = within_seconds(2.0, [&] { return message_of(s, box, 1); });
    EXPECT_NE(message.find("target V_f = 0.7 needs 89 fibres"), std::string::npos) << message;
    EXPECT_NE(message.find("saturates at 0.547 whatever max_attempts"), std::string::npos)
        << message;
    EXPECT_THROW(cdem::check_layout_feasible(s, box), cdem::LayoutError);
}

// Below saturation but more than the attempts allow: RSA runs out of attempts in bounded time
// and says how far it got.
TEST(RandomLayout, UnreachedTargetStopsAtMaxAttemptsAndSaysHowFarItGot) {
    const Box box{0.0, 0.0, 20.0, 20.0};
    const auto s = random_settings(0.52, 0.0, 0.0, 1.0, 20'000); // 66 fibres, 0.518 of the box
    EXPECT_NO_THROW(cdem::check_layout_feasible(s, box));
    const auto seed = cdem::test::test_seed(20240705);
    const auto message = within_seconds(2.0, [&] { return message_of(s, box, seed); });
    EXPECT_NE(message.find("target V_f = 0.52"), std::string::npos) << message;
    EXPECT_NE(message.find("in 20000 attempts (max_attempts = 20000)"), std::string::npos)
        << message;
    EXPECT_NE(message.find("of 66 fibres"), std::string::npos) << message;
    EXPECT_NE(message.find("min_gap 0"), std::string::npos) << message;
    EXPECT_NE(message.find("raise max_attempts"), std::string::npos) << message;
    const std::string key = "reached V_f = ";
    const auto at = message.find(key);
    ASSERT_NE(at, std::string::npos) << message;
    const double reached = std::stod(message.substr(at + key.size()));
    EXPECT_GT(reached, 0.30) << message; // RSA of touching disks passes 0.3 in 2·10⁴ attempts
    EXPECT_LT(reached, 0.52) << message;
}

TEST(RandomLayout, FibreLargerThanTheBoxOrLessThanHalfAFibreIsAnError) {
    const Box box{0.0, 0.0, 10.0, 4.0};
    const auto fat = message_of(random_settings(0.3, 0.0, 0.5, 1.8), box, 1);
    EXPECT_NE(fat.find("does not fit"), std::string::npos) << fat;
    EXPECT_NE(fat.find("needs 5.4"), std::string::npos) << fat;                // 2 (1.8 + 0.9)
    const auto few = message_of(random_settings(0.03, 0.0, 0.0, 1.0), box, 1); // 0.38 fibres
    EXPECT_NE(few.find("less than half a fibre"), std::string::npos) << few;
}

// --- presets -----------------------------------------------------------------------------------

TEST(Presets, ValuesAndUnknownNames) {
    const auto dense = cdem::fibre_preset("dense", 2.0);
    EXPECT_EQ(dense.arrangement, "random");
    EXPECT_EQ(dense.radius, 2.0);
    EXPECT_EQ(dense.volume_fraction, 0.40);
    EXPECT_DOUBLE_EQ(dense.min_gap, 0.2);
    EXPECT_DOUBLE_EQ(dense.edge_gap, 0.1);
    const auto dilute = cdem::fibre_preset("dilute", 2.0);
    EXPECT_EQ(dilute.volume_fraction, 0.10);
    EXPECT_DOUBLE_EQ(dilute.min_gap, 2.0);
    EXPECT_DOUBLE_EQ(dilute.edge_gap, 1.0);
    // dense is denser with a smaller gap (MODEL.md §8)
    EXPECT_GT(dense.volume_fraction, dilute.volume_fraction);
    EXPECT_LT(dense.min_gap, dilute.min_gap);
    try {
        cdem::fibre_preset("sparse", 1.0);
        ADD_FAILURE() << "no exception for an unknown preset";
    } catch (const std::invalid_argument& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("sparse"), std::string::npos) << m;
        EXPECT_NE(m.find("dense"), std::string::npos) << m;
        EXPECT_NE(m.find("dilute"), std::string::npos) << m;
    }
    EXPECT_THROW(cdem::fibre_preset("dense", 0.0), std::invalid_argument);
}

TEST(Presets, ProduceValidLayoutsInSquareAndOblongBoxes) {
    const auto seed = cdem::test::test_seed(20240706);
    for (const auto* name : {"dense", "dilute"})
        for (const double r : {1.0, 5e-4})
            for (const Box& unit : {Box{0.0, 0.0, 30.0, 30.0}, Box{0.0, 0.0, 40.0, 20.0}})
                for (std::uint64_t k = 0; k < 3; ++k) {
                    const auto s = cdem::fibre_preset(name, r);
                    const Box box{unit.xmin * r, unit.ymin * r, unit.xmax * r, unit.ymax * r};
                    const auto layout = cdem::generate_fibre_layout(s, box, seed + k);
                    SCOPED_TRACE(std::string(name) + ", r " + std::to_string(r));
                    const double circle = pi * r * r, area = box.width() * box.height();
                    EXPECT_EQ(static_cast<std::int64_t>(layout.fibres.size()),
                              std::llround(s.volume_fraction * area / circle));
                    EXPECT_LE(std::abs(layout.fraction_of_box - s.volume_fraction),
                              0.5 * circle / area + 1e-14);
                    expect_valid(layout, s, box);
                }
}

// --- regular arrays ----------------------------------------------------------------------------

// Distances from fibre k to all others: the nearest ones and how many share that distance.
std::pair<double, int> nearest(const std::vector<Circle>& c, std::size_t k) {
    double best = inf;
    for (std::size_t j = 0; j < c.size(); ++j)
        if (j != k)
            best = std::min(best, std::hypot(c[j].x - c[k].x, c[j].y - c[k].y));
    int count = 0;
    for (std::size_t j = 0; j < c.size(); ++j)
        if (j != k && std::hypot(c[j].x - c[k].x, c[j].y - c[k].y) < best * (1 + 1e-9))
            ++count;
    return {best, count};
}

void expect_centred(const std::vector<Circle>& c, const Box& box) {
    double xlo = inf, xhi = -inf, ylo = inf, yhi = -inf;
    for (const auto& f : c) {
        xlo = std::min(xlo, f.x);
        xhi = std::max(xhi, f.x);
        ylo = std::min(ylo, f.y);
        yhi = std::max(yhi, f.y);
    }
    EXPECT_NEAR(xlo - box.xmin, box.xmax - xhi, 1e-12 * box.width());
    EXPECT_NEAR(ylo - box.ymin, box.ymax - yhi, 1e-12 * box.height());
}

// A box of whole unit cells holds exactly the target V_f; every fibre's nearest neighbours are
// at the pitch: 4 of them inside a square array, 6 inside a hexagonal one.
TEST(RegularLayout, SquareArrayPitchCountAndCentring) {
    const double vf = 0.3, a = std::sqrt(pi / vf);
    const Box box{1.0, -2.0, 1.0 + 5 * a, -2.0 + 4 * a};
    const auto s = array_settings("square", vf, 0.2, 0.1);
    const auto layout = cdem::generate_fibre_layout(s, box, 1);
    ASSERT_EQ(layout.fibres.size(), 20U);
    EXPECT_NEAR(layout.fraction_of_box, vf, 1e-12);
    EXPECT_NEAR(layout.min_gap, a - 2.0, 1e-12);
    EXPECT_NEAR(layout.min_edge_gap, a / 2 - 1.0, 1e-12);
    expect_valid(layout, s, box);
    expect_centred(layout.fibres, box);
    for (std::size_t k = 0; k < layout.fibres.size(); ++k) {
        const auto [d, n] = nearest(layout.fibres, k);
        EXPECT_NEAR(d, a, 1e-12) << k;
        const auto& f = layout.fibres[k];
        const bool interior =
            f.x > box.xmin + a && f.x < box.xmax - a && f.y > box.ymin + a && f.y < box.ymax - a;
        if (interior) {
            EXPECT_EQ(n, 4) << k;
        }
    }
}

TEST(RegularLayout, HexagonalArrayPitchCountAndCentring) {
    const double vf = 0.1, a = std::sqrt(2 * pi / (std::numbers::sqrt3 * vf)),
                 h = a * std::numbers::sqrt3 / 2;
    const Box box{0.0, 0.0, 6 * a, 4 * h};
    const auto s = array_settings("hexagonal", vf, 0.5, 0.4);
    const auto layout = cdem::generate_fibre_layout(s, box, 1);
    ASSERT_EQ(layout.fibres.size(), 24U);
    EXPECT_NEAR(layout.fraction_of_box, vf, 1e-12);
    expect_valid(layout, s, box);
    expect_centred(layout.fibres, box);
    int interior = 0;
    for (std::size_t k = 0; k < layout.fibres.size(); ++k) {
        const auto [d, n] = nearest(layout.fibres, k);
        EXPECT_NEAR(d, a, 1e-12) << k;
        const auto& f = layout.fibres[k];
        if (f.x > a && f.x < box.xmax - a && f.y > h && f.y < box.ymax - h) {
            EXPECT_EQ(n, 6) << k;
            ++interior;
        }
    }
    EXPECT_GT(interior, 0);
    // Rows a √3/2 apart, alternate rows shifted by half a pitch.
    std::vector<double> ys;
    for (const auto& f : layout.fibres)
        ys.push_back(f.y);
    std::sort(ys.begin(), ys.end());
    ys.erase(std::unique(ys.begin(), ys.end(),
                         [](double p, double q) { return std::abs(p - q) < 1e-9; }),
             ys.end());
    ASSERT_EQ(ys.size(), 4U);
    for (std::size_t j = 1; j < ys.size(); ++j)
        EXPECT_NEAR(ys[j] - ys[j - 1], h, 1e-12);
}

// In a box that is not a whole number of cells, each axis holds round(side / pitch) positions,
// or fewer when the edge gap would break, but never fewer than fit with that edge gap. Per axis
// the count n (per row, for the columns) thus satisfies
//   min(side/p − ½, (side − 2(r + edge_gap))/p + ε) ≤ n ≤ side/p + ½,
// with p the pitch per fibre along the axis: a (square), a along a row and a √3/2 across rows
// (hexagonal, where rows alternate between ⌈K/2⌉ and ⌊K/2⌋ fibres for K half-columns, giving
// ±¼ per row and at most half a fibre over the whole array).
TEST(RegularLayout, ArbitraryBoxKeepsGapsAndStaysWithinItsEdgeCells) {
    for (const auto* arrangement : {"square", "hexagonal"})
        for (const double vf : {0.05, 0.1, 0.3, 0.5, 0.7})
            for (const Box& box : {Box{0.0, 0.0, 31.7, 23.3}, Box{-3.0, 0.0, 12.0, 40.0},
                                   Box{0.0, 0.0, 9.0, 100.0}, Box{5.0, 5.0, 61.3, 47.9}})
                for (const double edge : {0.0, 0.05, 0.6}) {
                    const bool square = std::string(arrangement) == "square";
                    if (square && vf > pi / 4.4)
                        continue; // denser than a square array with gap 0.1 holds
                    const auto s = array_settings(arrangement, vf, 0.1, edge);
                    const auto layout = cdem::generate_fibre_layout(s, box, 1);
                    SCOPED_TRACE(std::string(arrangement) + " V_f " + std::to_string(vf) +
                                 ", edge gap " + std::to_string(edge) + ", box " +
                                 std::to_string(box.width()) + " x " +
                                 std::to_string(box.height()));
                    expect_valid(layout, s, box);
                    expect_centred(layout.fibres, box);
                    const double a = square ? std::sqrt(pi / vf)
                                            : std::sqrt(2 * pi / (std::numbers::sqrt3 * vf));
                    const double row = square ? a : a * std::numbers::sqrt3 / 2;
                    for (std::size_t k = 0; k < layout.fibres.size(); ++k)
                        EXPECT_NEAR(nearest(layout.fibres, k).first, a, 1e-12);
                    const double reach = 2.0 * (1.0 + edge);
                    const double round_x = square ? 0.5 : 0.25;
                    auto lower = [&](double side, double p, double rounding_loss) {
                        return std::min(side / p - rounding_loss, (side - reach) / p);
                    };
                    const double nx_lo = lower(box.width(), a, round_x),
                                 ny_lo = lower(box.height(), row, 0.5);
                    const double nx_hi = box.width() / a + round_x,
                                 ny_hi = box.height() / row + 0.5;
                    const double n = static_cast<double>(layout.fibres.size());
                    EXPECT_GE(n, std::max(1.0, nx_lo * ny_lo) - 1e-9);
                    EXPECT_LE(n, nx_hi * ny_hi + (square ? 0.0 : 0.5) + 1e-9);
                }
}

// One hexagonal row (a box lower than two rows) is centred too, whatever the parity of K.
TEST(RegularLayout, SingleHexagonalRowIsCentred) {
    for (const double width : {42.5, 43.0, 41.0, 44.2}) {
        const Box box{0.0, 0.0, width, 2.5};
        const auto s = array_settings("hexagonal", 0.3, 0.1, 0.0);
        const auto layout = cdem::generate_fibre_layout(s, box, 1);
        SCOPED_TRACE("width " + std::to_string(width));
        expect_valid(layout, s, box);
        expect_centred(layout.fibres, box);
        EXPECT_GE(layout.fibres.size(), 11U);
    }
}

TEST(RegularLayout, PitchBelowTwoRadiiPlusGapIsAnErrorWithTheNumbers) {
    const Box box{0.0, 0.0, 30.0, 30.0};
    // square: a = √(π/0.7) = 2.1186, gap 0.1186 < 0.2; at most π/2.2² = 0.649
    const auto sq = message_of(array_settings("square", 0.7, 0.2, 0.0), box, 1);
    EXPECT_NE(sq.find("target V_f = 0.7"), std::string::npos) << sq;
    EXPECT_NE(sq.find("pitch of 2.11849"), std::string::npos) << sq;
    EXPECT_NE(sq.find("at most V_f = 0.649"), std::string::npos) << sq;
    // hexagonal holds up to π/(2√3) = 0.9069 touching; V_f 0.85 with gap 0.1 holds at most 0.8226
    const auto hex = message_of(array_settings("hexagonal", 0.85, 0.1, 0.0), box, 1);
    EXPECT_NE(hex.find("target V_f = 0.85"), std::string::npos) << hex;
    EXPECT_NE(hex.find("at most V_f = 0.822"), std::string::npos) << hex;
    // an array that fits (hexagonal 0.85 touching) is accepted
    EXPECT_NO_THROW(
        cdem::generate_fibre_layout(array_settings("hexagonal", 0.85, 0.0, 0.0), box, 1));
}

// Jitter: every centre within `jitter` of its lattice site, some moved by much of it, gaps kept
// even when the jitter exceeds (a − 2r − gap)/2 and re-draws are needed.
TEST(RegularLayout, JitterMovesWithinItsAmplitudeAndKeepsGaps) {
    const auto seed = cdem::test::test_seed(20240707);
    const Box box{0.0, 0.0, 40.0, 30.0};
    for (const auto* arrangement : {"square", "hexagonal"})
        // (a − 2r − gap)/2, below which no move can break a gap: 0.40 square, 0.51 hexagonal
        for (const double jitter : {0.05, 0.45, 1.5}) {
            const auto s = array_settings(arrangement, 0.35, 0.2, 0.1, jitter);
            auto plain = s;
            plain.jitter = 0.0;
            const auto sites = cdem::generate_fibre_layout(plain, box, seed);
            const auto layout = cdem::generate_fibre_layout(s, box, seed);
            SCOPED_TRACE(std::string(arrangement) + " jitter " + std::to_string(jitter));
            ASSERT_EQ(layout.fibres.size(), sites.fibres.size());
            double largest = 0.0;
            for (std::size_t k = 0; k < sites.fibres.size(); ++k) {
                const double d = std::hypot(layout.fibres[k].x - sites.fibres[k].x,
                                            layout.fibres[k].y - sites.fibres[k].y);
                EXPECT_LE(d, jitter * (1 + 1e-12)) << k;
                largest = std::max(largest, d);
            }
            EXPECT_GT(largest, 0.8 * jitter);
            expect_valid(layout, s, box);
            expect_identical(layout, cdem::generate_fibre_layout(s, box, seed));
            const auto other = cdem::generate_fibre_layout(s, box, seed + 1);
            EXPECT_NE(other.fibres[0].x, layout.fibres[0].x);
        }
}

TEST(RegularLayout, JitterThatCannotKeepTheGapsIsAnError) {
    // Touching pitch (V_f = π/4 − ε) leaves no room for any move in the square array's interior.
    const auto s = array_settings("square", 0.78, 0.0, 0.0, 0.5);
    const auto message = message_of(s, Box{0.0, 0.0, 20.0, 20.0}, 1);
    EXPECT_NE(message.find("jitter = 0.5"), std::string::npos) << message;
    EXPECT_NE(message.find("lower jitter"), std::string::npos) << message;
}

// --- single fibre, none, malformed settings -------------------------------------------------

TEST(SingleLayout, OneFibreAtTheBoxCentre) {
    const Box box{-1.0, 2.0, 9.0, 6.0};
    const FibreLayoutSettings s{"single", 1.5, 0.0, 0.0, 0.25, 0.0, 0};
    const auto layout = cdem::generate_fibre_layout(s, box, 7);
    ASSERT_EQ(layout.fibres.size(), 1U);
    EXPECT_EQ(layout.fibres[0].x, 4.0);
    EXPECT_EQ(layout.fibres[0].y, 4.0);
    EXPECT_EQ(layout.fibres[0].radius, 1.5);
    EXPECT_NEAR(layout.fraction_of_box, pi * 2.25 / 40.0, 1e-15);
    EXPECT_EQ(layout.min_gap, inf);
    EXPECT_DOUBLE_EQ(layout.min_edge_gap, 0.5);
    auto tight = s;
    tight.edge_gap = 0.6; // 2 (1.5 + 0.6) = 4.2 > 4
    EXPECT_THROW(cdem::generate_fibre_layout(tight, box, 7), LayoutError);
}

TEST(SingleLayout, NoneIsEmptyAndMalformedSettingsAreInvalidArguments) {
    const Box box{0.0, 0.0, 10.0, 10.0};
    const auto none = cdem::generate_fibre_layout({"none", 0.0, 0.0, 0.0, 0.0, 0.0, 0}, box, 1);
    EXPECT_TRUE(none.fibres.empty());
    EXPECT_EQ(none.fraction_of_box, 0.0);
    EXPECT_EQ(none.min_gap, inf);
    EXPECT_EQ(none.min_edge_gap, inf);
    try {
        cdem::generate_fibre_layout({"triangular", 1.0, 0.3, 0.0, 0.0, 0.0, 10}, box, 1);
        ADD_FAILURE() << "no exception for an unknown arrangement";
    } catch (const std::invalid_argument& e) {
        const std::string m = e.what();
        for (const auto* name : {"triangular", "none", "single", "random", "square", "hexagonal"})
            EXPECT_NE(m.find(name), std::string::npos) << m;
    }
    const auto good = random_settings(0.3, 0.1, 0.1, 1.0, 1000);
    auto bad = good;
    bad.radius = -1.0;
    EXPECT_THROW(cdem::generate_fibre_layout(bad, box, 1), std::invalid_argument);
    bad = good;
    bad.volume_fraction = 1.0;
    EXPECT_THROW(cdem::generate_fibre_layout(bad, box, 1), std::invalid_argument);
    bad = good;
    bad.min_gap = -0.1;
    EXPECT_THROW(cdem::generate_fibre_layout(bad, box, 1), std::invalid_argument);
    bad = good;
    bad.edge_gap = std::nan("");
    EXPECT_THROW(cdem::generate_fibre_layout(bad, box, 1), std::invalid_argument);
    bad = good;
    bad.max_attempts = 0;
    EXPECT_THROW(cdem::generate_fibre_layout(bad, box, 1), std::invalid_argument);
    auto jittered = array_settings("square", 0.3, 0.1, 0.1, -1.0);
    EXPECT_THROW(cdem::generate_fibre_layout(jittered, box, 1), std::invalid_argument);
    EXPECT_THROW(cdem::generate_fibre_layout(good, Box{0.0, 0.0, 0.0, 10.0}, 1),
                 std::invalid_argument);
    EXPECT_THROW(cdem::generate_fibre_layout(good, Box{0.0, 0.0, 1e9, 1e9}, 1), LayoutError);
}

// measure_layout's sweep against the all-pairs minimum, on circles of mixed radii, overlaps
// included.
TEST(MeasureLayout, MatchesBruteForceOnRandomCircles) {
    Random rng(cdem::test::test_seed(20240708));
    const Box box{0.0, 0.0, 50.0, 50.0};
    for (int trial = 0; trial < 50; ++trial) {
        std::vector<Circle> c;
        const int n = 2 + trial * 4;
        for (int k = 0; k < n; ++k)
            c.push_back({rng.uniform(0.0, 50.0), rng.uniform(0.0, 50.0), rng.uniform(0.1, 3.0)});
        const auto m = cdem::measure_layout(c, box);
        EXPECT_NEAR(m.min_gap, brute_min_gap(c), 1e-12);
        EXPECT_NEAR(m.min_edge_gap, brute_min_edge_gap(c, box), 1e-12);
    }
}

// --- phases and holes ------------------------------------------------------------------------

Particles random_disks(Random& rng, std::size_t n, const Box& box) {
    Particles p;
    for (std::size_t k = 0; k < n; ++k)
        p.add(rng.uniform(box.xmin, box.xmax), rng.uniform(box.ymin, box.ymax),
              rng.uniform(0.05, 0.15), 2500.0, 1.0);
    return p;
}

bool inside_brute(const std::vector<Circle>& circles, double x, double y) {
    for (const auto& c : circles)
        if (std::hypot(x - c.x, y - c.y) <= c.radius)
            return true;
    return false;
}

TEST(Phases, AssignFibrePhaseMatchesTheBruteForceDefinition) {
    Random rng(cdem::test::test_seed(20240709));
    const Box box{0.0, 0.0, 20.0, 20.0};
    for (int trial = 0; trial < 5; ++trial) {
        auto p = random_disks(rng, 20000, box);
        for (auto& ph : p.phase)
            ph = Phase::fibre; // overwritten: outside every circle is matrix
        std::vector<Circle> fibres;
        for (int k = 0; k < 10 + 30 * trial; ++k) // mixed radii, some overlapping, some outside
            fibres.push_back(
                {rng.uniform(-2.0, 22.0), rng.uniform(-2.0, 22.0), rng.uniform(0.2, 2.5)});
        cdem::assign_fibre_phase(p, fibres);
        std::size_t in = 0;
        for (std::size_t k = 0; k < p.size(); ++k) {
            const bool fibre = inside_brute(fibres, p.x[k], p.y[k]);
            in += fibre;
            ASSERT_EQ(p.phase[k], fibre ? Phase::fibre : Phase::matrix)
                << "disk " << k << " at " << p.x[k] << ", " << p.y[k];
        }
        EXPECT_GT(in, 100U);
        EXPECT_LT(in, p.size());
    }
    // The boundary belongs to the fibre (distance ≤ radius, MODEL.md §8).
    Particles p;
    p.add(3.0, 1.0, 0.1, 1.0, 1.0); // distance exactly 2
    p.add(1.0, -1.0, 0.1, 1.0, 1.0);
    p.add(1.0, 3.0000001, 0.1, 1.0, 1.0); // just outside
    cdem::assign_fibre_phase(p, {{1.0, 1.0, 2.0}});
    EXPECT_EQ(p.phase[0], Phase::fibre);
    EXPECT_EQ(p.phase[1], Phase::fibre);
    EXPECT_EQ(p.phase[2], Phase::matrix);
    cdem::assign_fibre_phase(p, {});
    EXPECT_EQ(p.phase[0], Phase::matrix);
}

TEST(Holes, RemoveDisksInHolesKeepsExactlyTheDisksOutsideInOrder) {
    Random rng(cdem::test::test_seed(20240710));
    const Box box{0.0, 0.0, 10.0, 10.0};
    auto p = random_disks(rng, 5000, box);
    // Every field distinct per disk, so that a field copied from the wrong disk shows.
    for (std::size_t k = 0; k < p.size(); ++k) {
        const double t = static_cast<double>(k);
        p.phi[k] = t + 0.1;
        p.vx[k] = t + 0.2;
        p.vy[k] = t + 0.3;
        p.omega[k] = t + 0.4;
        p.fx[k] = t + 0.5;
        p.fy[k] = t + 0.6;
        p.torque[k] = t + 0.7;
        p.x0[k] = t + 0.8;
        p.y0[k] = t + 0.9;
        p.phi0[k] = t + 1.1;
        p.phase[k] = k % 3 ? Phase::matrix : Phase::fibre;
        p.held[k] = static_cast<std::uint8_t>(k % 8);
    }
    const std::vector<Circle> holes = {{5.0, 5.0, 1.0}, {0.0, 0.0, 2.0}, {7.5, 2.5, 0.5}};
    const auto q = cdem::remove_disks_in_holes(p, holes);
    std::vector<std::size_t> kept;
    for (std::size_t k = 0; k < p.size(); ++k)
        if (!inside_brute(holes, p.x[k], p.y[k]))
            kept.push_back(k);
    ASSERT_EQ(q.size(), kept.size());
    EXPECT_LT(kept.size(), p.size());
    for (const auto* v : {&q.y, &q.phi, &q.vx, &q.vy, &q.omega, &q.fx, &q.fy, &q.torque, &q.x0,
                          &q.y0, &q.phi0, &q.radius, &q.mass, &q.inertia})
        ASSERT_EQ(v->size(), kept.size());
    ASSERT_EQ(q.phase.size(), kept.size());
    ASSERT_EQ(q.held.size(), kept.size());
    for (std::size_t n = 0; n < kept.size(); ++n) {
        const auto k = kept[n];
        ASSERT_EQ(q.x[n], p.x[k]) << n;
        ASSERT_EQ(q.y[n], p.y[k]) << n;
        ASSERT_EQ(q.phi[n], p.phi[k]);
        ASSERT_EQ(q.vx[n], p.vx[k]);
        ASSERT_EQ(q.vy[n], p.vy[k]);
        ASSERT_EQ(q.omega[n], p.omega[k]);
        ASSERT_EQ(q.fx[n], p.fx[k]);
        ASSERT_EQ(q.fy[n], p.fy[k]);
        ASSERT_EQ(q.torque[n], p.torque[k]);
        ASSERT_EQ(q.x0[n], p.x0[k]);
        ASSERT_EQ(q.y0[n], p.y0[k]);
        ASSERT_EQ(q.phi0[n], p.phi0[k]);
        ASSERT_EQ(q.radius[n], p.radius[k]);
        ASSERT_EQ(q.mass[n], p.mass[k]);
        ASSERT_EQ(q.inertia[n], p.inertia[k]);
        ASSERT_EQ(q.phase[n], p.phase[k]);
        ASSERT_EQ(q.held[n], p.held[k]);
    }
    EXPECT_EQ(cdem::remove_disks_in_holes(p, {}).size(), p.size());
    // A disk centred on a hole's rim is in the hole (distance ≤ radius).
    Particles r;
    r.add(6.0, 5.0, 0.1, 1.0, 1.0);
    r.add(6.5, 5.0, 0.1, 1.0, 1.0);
    const auto s = cdem::remove_disks_in_holes(r, {{5.0, 5.0, 1.0}});
    ASSERT_EQ(s.size(), 1U);
    EXPECT_EQ(s.x[0], 6.5);
}

// Hand-made: radii 1, 2, 3 (areas π, 4π, 9π); the disk of radius 2 is the fibre phase; two
// fibre circles, one holding disks 0 and 1, one holding none.
TEST(Phases, PhaseReportOnAHandMadeCase) {
    Particles p;
    p.add(0.0, 0.0, 1.0, 1.0, 1.0, Phase::matrix);
    p.add(1.0, 0.0, 2.0, 1.0, 1.0, Phase::fibre);
    p.add(10.0, 0.0, 3.0, 1.0, 1.0, Phase::matrix);
    const std::vector<Circle> fibres = {{0.5, 0.0, 1.0}, {5.0, 5.0, 1.0}};
    const auto r = cdem::phase_report(p, fibres);
    EXPECT_DOUBLE_EQ(r.fibre_fraction_disks, 4.0 / 14.0);
    EXPECT_EQ(r.fibre_disks, 1);
    EXPECT_EQ(r.n_fibres, 2);
    EXPECT_EQ(r.min_disks_per_fibre, 0);
    EXPECT_EQ(r.empty_fibres, 1);
    const auto one = cdem::phase_report(p, {fibres[0]});
    EXPECT_EQ(one.min_disks_per_fibre, 2);
    EXPECT_EQ(one.empty_fibres, 0);
    const auto empty = cdem::phase_report(Particles{}, {});
    EXPECT_EQ(empty.fibre_fraction_disks, 0.0);
    EXPECT_EQ(empty.n_fibres, 0);
}

// The whole chain on a lattice-like set of disks: a layout, its phases, the fibre area fraction
// of the disks close to the layout's V_f when fibres span many disks.
TEST(Phases, FibreDiskFractionFollowsTheLayout) {
    const auto seed = cdem::test::test_seed(20240711);
    Particles p;
    const double d = 0.1; // square grid of disks, radius d/2
    for (int j = 0; j < 300; ++j)
        for (int i = 0; i < 300; ++i)
            p.add((i + 0.5) * d, (j + 0.5) * d, 0.5 * d, 1.0, 1.0);
    const Box box{0.0, 0.0, 30.0, 30.0};
    const auto layout = cdem::generate_fibre_layout(cdem::fibre_preset("dense", 1.5), box, seed);
    cdem::assign_fibre_phase(p, layout.fibres);
    const auto r = cdem::phase_report(p, layout.fibres);
    EXPECT_EQ(r.n_fibres, static_cast<std::int64_t>(layout.fibres.size()));
    EXPECT_NEAR(r.fibre_fraction_disks, layout.fraction_of_box, 0.01);
    EXPECT_EQ(r.empty_fibres, 0);
    EXPECT_GT(r.min_disks_per_fibre, 650); // π 15² ≈ 707 grid points per fibre
}

} // namespace
