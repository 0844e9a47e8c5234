// The debonding–matrix competition of a failed specimen (core/debonding.hpp) on hand-built
// fibres and paths whose answers are known: the longest debonded arc of evenly and unevenly
// spaced interface bonds (a run across angle 0 is one run, all broken is 360°), the fibres
// counted as debonded at the threshold, the path's length fraction within the band of a fibre's
// edge and the fibres it links, and the same numbers after a rigid motion of everything.
#include "core/debonding.hpp"

#include "test_seed.hpp"

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/uniform_real_distribution.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

using namespace cdem;

namespace {

constexpr double pi = std::numbers::pi;

// A fibre of radius r at (cx, cy) with n interface bonds at the polar angles `angles` [rad]:
// each joins a fibre disk just inside the edge to a matrix disk just outside, on one ray.
struct Ring {
    Particles p;
    Bonds b;
};

void add_fibre(Ring& ring, double cx, double cy, double r, const std::vector<double>& angles,
               const std::vector<bool>& broken) {
    for (std::size_t k = 0; k < angles.size(); ++k) {
        const double c = std::cos(angles[k]), s = std::sin(angles[k]);
        const auto inside = static_cast<std::int32_t>(ring.p.x0.size());
        for (const double d : {r - 0.5, r + 0.5}) {
            ring.p.x0.push_back(cx + d * c);
            ring.p.y0.push_back(cy + d * s);
            ring.p.phase.push_back(d < r ? Phase::fibre : Phase::matrix);
        }
        ring.b.i.push_back(inside);
        ring.b.j.push_back(inside + 1);
        ring.b.family.push_back(BondFamily::interface);
        ring.b.state.push_back(broken[k] ? BondState::broken : BondState::intact);
        ring.b.damage.push_back(broken[k] ? 1.0 : 0.0);
    }
}

std::vector<double> even(std::size_t n, double start = 0.0) {
    std::vector<double> a;
    for (std::size_t k = 0; k < n; ++k)
        a.push_back(start + 2.0 * pi * static_cast<double>(k) / static_cast<double>(n));
    return a;
}

DebondingOptions options(double arc = 30.0) {
    return {arc, 1.0, 0.05};
}

} // namespace

TEST(Debonding, LongestArcOfEvenlySpacedBonds) {
    // 36 bonds of 10° each: bonds 34, 35, 0, 1, 2 broken (a run across angle 0: 50°), and 10,
    // 11 (20°), and a lone 20 (10°)
    std::vector<bool> broken(36, false);
    for (const int k : {34, 35, 0, 1, 2, 10, 11, 20})
        broken[static_cast<std::size_t>(k)] = true;
    Ring ring;
    add_fibre(ring, 0.0, 0.0, 10.0, even(36), broken);
    const std::vector<Circle> fibres{{0.0, 0.0, 10.0}};
    const DebondingMeasures m = debonding_measures(ring.p, ring.b, fibres, {}, {}, options());
    EXPECT_EQ(m.interface_bonds, 36);
    EXPECT_DOUBLE_EQ(m.debonded_fraction, 8.0 / 36.0);
    EXPECT_NEAR(m.fibre_debonded_arc[0], 50.0, 1e-9);
    EXPECT_NEAR(m.largest_debonded_arc, 50.0, 1e-9);
    EXPECT_EQ(m.debonded_fibres, 1);
    EXPECT_EQ(debonding_measures(ring.p, ring.b, fibres, {}, {}, options(50.5)).debonded_fibres, 0);
    // no path: no fraction, no fibre linked
    EXPECT_TRUE(std::isnan(m.path_interface_fraction));
    EXPECT_EQ(m.linked_fibres, 0);
}

TEST(Debonding, UnevenSpacingWeighsEachBondByItsShareOfTheCircle) {
    // bonds at 0°, 10°, 20° and 200°: each stands for the arc halfway to its neighbours, so the
    // bonds at 0° and 10° broken cover (90 + 10)/2 + (10 + 10)/2 = 60°
    const std::vector<double> angles{0.0, 10.0 * pi / 180, 20.0 * pi / 180, 200.0 * pi / 180};
    Ring ring;
    add_fibre(ring, 3.0, -2.0, 10.0, angles, {true, true, false, false});
    const DebondingMeasures m =
        debonding_measures(ring.p, ring.b, {{3.0, -2.0, 10.0}}, {}, {}, options());
    EXPECT_NEAR(m.largest_debonded_arc, (160.0 + 10.0) / 2.0 + 10.0, 1e-9);
}

TEST(Debonding, AllBrokenIsTheWholeCircleAndFibresAreTheirOwn) {
    Ring ring;
    add_fibre(ring, 0.0, 0.0, 10.0, even(24), std::vector<bool>(24, true));
    add_fibre(ring, 40.0, 0.0, 10.0, even(24), std::vector<bool>(24, false));
    const std::vector<Circle> fibres{{0.0, 0.0, 10.0}, {40.0, 0.0, 10.0}};
    const DebondingMeasures m = debonding_measures(ring.p, ring.b, fibres, {}, {}, options());
    EXPECT_EQ(m.fibre_debonded_arc, (std::vector<double>{360.0, 0.0}));
    EXPECT_EQ(m.debonded_fibres, 1);
    EXPECT_DOUBLE_EQ(m.debonded_fraction, 0.5);
}

TEST(Debonding, PathAlongAnInterfaceAgainstThroughTheMatrix) {
    Ring ring;
    add_fibre(ring, 0.0, 0.0, 10.0, even(12), std::vector<bool>(12, false));
    add_fibre(ring, 0.0, 40.0, 10.0, even(12), std::vector<bool>(12, false));
    const std::vector<Circle> fibres{{0.0, 0.0, 10.0}, {0.0, 40.0, 10.0}};
    // a chord hugging the first fibre's edge (a polygon on its circle): all along the interface
    std::vector<double> x, y;
    for (int k = 0; k <= 18; ++k) {
        x.push_back(10.0 * std::cos(pi * k / 18.0));
        y.push_back(10.0 * std::sin(pi * k / 18.0));
    }
    DebondingMeasures m = debonding_measures(ring.p, ring.b, fibres, x, y, options());
    EXPECT_DOUBLE_EQ(m.path_interface_fraction, 1.0);
    EXPECT_EQ(m.linked_fibres, 1);
    // a straight line at x = 20 from y = -10 to 50: beyond every band
    m = debonding_measures(ring.p, ring.b, fibres, {20.0, 20.0}, {-10.0, 50.0}, options());
    EXPECT_DOUBLE_EQ(m.path_interface_fraction, 0.0);
    EXPECT_EQ(m.linked_fibres, 0);
    // from the first fibre's edge straight up to the second's: 2 of the 20 within the bands
    // (1 at each end), to the sampling step
    m = debonding_measures(ring.p, ring.b, fibres, {0.0, 0.0}, {10.0, 30.0}, options());
    EXPECT_NEAR(m.path_interface_fraction, 2.0 / 20.0, 0.05 / 20.0);
    EXPECT_EQ(m.linked_fibres, 2);
}

// A rigid motion of the fibres, the disks and the path together changes no number (to rounding).
TEST(Debonding, RigidMotionChangesNothing) {
    const std::uint64_t seed = test::test_seed(20261222);
    boost::random::mt19937_64 rng(seed);
    boost::random::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<bool> broken(30);
    for (std::size_t k = 0; k < broken.size(); ++k)
        broken[k] = u(rng) < 0.4;
    Ring ring;
    add_fibre(ring, 0.0, 0.0, 10.0, even(30, 0.013), broken);
    const std::vector<double> x{-15.0, -8.0, 0.0, 11.0, 25.0}, y{-3.0, 4.0, 10.6, 2.0, 3.0};
    const DebondingMeasures a =
        debonding_measures(ring.p, ring.b, {{0.0, 0.0, 10.0}}, x, y, options());
    const double t = 2.0 * pi * u(rng), dx = 100.0 * u(rng), dy = -50.0 * u(rng);
    auto move = [&](double& px, double& py) {
        const double mx = std::cos(t) * px - std::sin(t) * py + dx;
        py = std::sin(t) * px + std::cos(t) * py + dy;
        px = mx;
    };
    Ring moved = ring;
    for (std::size_t k = 0; k < moved.p.x0.size(); ++k)
        move(moved.p.x0[k], moved.p.y0[k]);
    std::vector<double> mx = x, my = y;
    for (std::size_t k = 0; k < mx.size(); ++k)
        move(mx[k], my[k]);
    double cx = 0.0, cy = 0.0;
    move(cx, cy);
    const DebondingMeasures b =
        debonding_measures(moved.p, moved.b, {{cx, cy, 10.0}}, mx, my, options());
    EXPECT_NEAR(a.largest_debonded_arc, b.largest_debonded_arc, 1e-9) << "seed " << seed;
    EXPECT_NEAR(a.path_interface_fraction, b.path_interface_fraction, 1e-9) << "seed " << seed;
    EXPECT_EQ(a.linked_fibres, b.linked_fibres) << "seed " << seed;
    EXPECT_GT(a.path_interface_fraction, 0.0);
    EXPECT_LT(a.path_interface_fraction, 1.0);
}

// Without fibres or interface bonds (a plate with a hole) the fractions are not defined.
TEST(Debonding, NoFibresNoFractions) {
    Ring ring;
    const DebondingMeasures m =
        debonding_measures(ring.p, ring.b, {}, {0.0, 10.0}, {0.0, 0.0}, options());
    EXPECT_TRUE(std::isnan(m.debonded_fraction));
    EXPECT_TRUE(std::isnan(m.damaged_fraction));
    EXPECT_TRUE(std::isnan(m.path_interface_fraction));
    EXPECT_EQ(m.linked_fibres, 0);
    EXPECT_EQ(m.debonded_fibres, 0);
}

TEST(Debonding, RefusesNonPositiveSampling) {
    Ring ring;
    EXPECT_THROW(debonding_measures(ring.p, ring.b, {}, {}, {}, {30.0, 1.0, 0.0}),
                 std::invalid_argument);
}
