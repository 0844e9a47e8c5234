// Crack geometry of a failed specimen (MODEL.md §9, core/crack.hpp): straight rows of failed
// disks across and along the load give one crack at 90°, 60° or 30°, straight and as long as the
// row; rows one intact row apart are one crack, farther apart two, largest first; a V has the
// tortuosity of its geometry; a debonded ring is a crack of bonds alone starting at its earliest
// bond, whose polar angle on the fibre is read; the polar angle folds to [0°, 90°]; lengths and
// angles do not change under a rigid motion; the same input gives the same bits.
#include "core/bonding.hpp"
#include "core/crack.hpp"
#include "core/geometry.hpp"
#include "core/lattice.hpp"
#include "tests/test_seed.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace {

using cdem::Bonds;
using cdem::Circle;
using cdem::CrackInput;
using cdem::CrackPattern;
using cdem::Particles;
using cdem::test::Random;
constexpr double pi = std::numbers::pi;
constexpr double R = 1e-3; // disk radius [m]

struct Specimen {
    Particles p;
    Bonds b;
    std::int64_t columns, rows;
};

// A lattice cell: row r, column c (odd rows hold one disk fewer, shifted right by R).
struct Cell {
    std::int64_t r, c;
};

std::int32_t id(const Specimen& s, Cell k) {
    return static_cast<std::int32_t>((k.r + 1) / 2 * s.columns + k.r / 2 * (s.columns - 1) + k.c);
}

// Rigid motion of positions and directions: rotation by angle about the origin, then (tx, ty).
struct Motion {
    double angle = 0.0, tx = 0.0, ty = 0.0;
    void point(double& x, double& y) const {
        const double c = std::cos(angle), s = std::sin(angle);
        const double px = x, py = y;
        x = c * px - s * py + tx;
        y = s * px + c * py + ty;
    }
    void direction(double& x, double& y) const {
        const double c = std::cos(angle), s = std::sin(angle);
        const double px = x, py = y;
        x = c * px - s * py;
        y = s * px + c * py;
    }
};

// A triangular lattice of disks of radius R, moved rigidly, every touching pair bonded.
Specimen lattice(std::int64_t columns, std::int64_t rows, const Motion& motion = {}) {
    Specimen s{cdem::triangular_lattice({columns, rows, R, 2500.0, 1.0}), {}, columns, rows};
    for (std::size_t k = 0; k < s.p.size(); ++k)
        motion.point(s.p.x[k], s.p.y[k]);
    cdem::add_beams(s.p, cdem::close_pairs(s.p, 0.01 * R), cdem::BeamMaterial{1e9, 0.5}, s.b);
    return s;
}

// The cells from start along a lattice direction (0°, 60° or 120°), count cells in all.
std::vector<Cell> line(Cell start, int direction, std::int64_t count) {
    std::vector<Cell> out{start};
    while (static_cast<std::int64_t>(out.size()) < count) {
        Cell k = out.back();
        const bool odd = k.r % 2 == 1;
        if (direction == 0)
            ++k.c;
        else if (direction == 60)
            k = {k.r + 1, odd ? k.c + 1 : k.c};
        else
            k = {k.r + 1, odd ? k.c : k.c - 1};
        out.push_back(k);
    }
    return out;
}

// RDEF's record: the disks fail at their steps and lose all their bonds, each bond at the
// earliest failure of its two ends.
CrackInput rdef(Specimen& s, const std::vector<std::pair<Cell, std::int64_t>>& failures) {
    CrackInput in;
    in.disk_failed_at.assign(s.p.size(), -1);
    for (const auto& [cell, step] : failures)
        in.disk_failed_at[static_cast<std::size_t>(id(s, cell))] = step;
    in.bond_broken_at.assign(s.b.size(), -1);
    for (std::size_t k = 0; k < s.b.size(); ++k) {
        std::int64_t step = -1;
        for (const auto end : {s.b.i[k], s.b.j[k]}) {
            const std::int64_t f = in.disk_failed_at[static_cast<std::size_t>(end)];
            if (f >= 0 && (step < 0 || f < step))
                step = f;
        }
        if (step >= 0) {
            in.bond_broken_at[k] = step;
            s.b.state[k] = cdem::BondState::broken;
        }
    }
    return in;
}

std::vector<std::pair<Cell, std::int64_t>> at_step(const std::vector<Cell>& cells,
                                                   std::int64_t step) {
    std::vector<std::pair<Cell, std::int64_t>> out;
    for (const Cell& c : cells)
        out.emplace_back(c, step);
    return out;
}

double centre_distance(const Specimen& s, Cell a, Cell b) {
    const auto i = static_cast<std::size_t>(id(s, a)), j = static_cast<std::size_t>(id(s, b));
    return std::hypot(s.p.x[j] - s.p.x[i], s.p.y[j] - s.p.y[i]);
}

// disk_group and bond_group list exactly the disks and bonds of each crack.
void expect_groups_consistent(const CrackPattern& cp, const CrackInput& in) {
    std::vector<std::int32_t> disk(in.disk_failed_at.size(), -1),
        bond(in.bond_broken_at.size(), -1);
    for (std::size_t c = 0; c < cp.cracks.size(); ++c) {
        for (const auto d : cp.cracks[c].disks)
            disk[static_cast<std::size_t>(d)] = static_cast<std::int32_t>(c);
        for (const auto e : cp.cracks[c].bonds)
            bond[static_cast<std::size_t>(e)] = static_cast<std::int32_t>(c);
    }
    EXPECT_EQ(cp.disk_group, disk);
    EXPECT_EQ(cp.bond_group, bond);
    for (std::size_t k = 0; k < disk.size(); ++k)
        EXPECT_EQ(disk[k] >= 0, in.disk_failed_at[k] >= 0) << "disk " << k;
    for (std::size_t k = 0; k < bond.size(); ++k)
        EXPECT_EQ(bond[k] >= 0, in.bond_broken_at[k] >= 0) << "bond " << k;
}

// The polyline in disk radii, for failure messages.
std::string path_of(const cdem::Crack& k) {
    std::string out = "path [R]:";
    for (std::size_t v = 0; v < k.path_x.size(); ++v)
        out +=
            " (" + std::to_string(k.path_x[v] / R) + ", " + std::to_string(k.path_y[v] / R) + ")";
    return out;
}

std::int64_t broken_bonds(const CrackInput& in) {
    return std::count_if(in.bond_broken_at.begin(), in.bond_broken_at.end(),
                         [](std::int64_t s) { return s >= 0; });
}

// ---------------------------------------------------------------------------------------------
// Straight cracks

// A lattice row turned upright (the lattice rotated by 90°), failed edge to edge from its middle
// outwards, with the load along x: the mode-I crack of tension, straight, across the load, as
// long as the row (within one diameter: the crack reaches half a bond beyond its end disks), and
// starting at the middle disk, which failed first.
TEST(CrackGeometry, RowAcrossTheLoadIsOneStraightCrackAtNinetyDegrees) {
    Specimen s = lattice(60, 9, {pi / 2, 0.0, 0.0});
    std::vector<std::pair<Cell, std::int64_t>> failures;
    for (std::int64_t c = 0; c < 60; ++c)
        failures.push_back({{4, c}, 100 + std::abs(c - 30)});
    const CrackInput in = rdef(s, failures);
    const CrackPattern cp = cdem::crack_pattern(s.p, s.b, in);
    ASSERT_EQ(cp.cracks.size(), 1u);
    const auto& k = cp.cracks[0];
    EXPECT_EQ(k.disks.size(), 60u);
    EXPECT_EQ(static_cast<std::int64_t>(k.bonds.size()), broken_bonds(in));
    EXPECT_NEAR(k.mean_angle, 90.0, 1.0);
    EXPECT_GE(k.tortuosity, 1.0);
    EXPECT_LE(k.tortuosity, 1.05);
    const double extent = centre_distance(s, {4, 0}, {4, 59});
    EXPECT_NEAR(k.length, extent, 2.0 * R);
    EXPECT_EQ(k.disks.front(), id(s, {4, 30})); // failure order
    EXPECT_EQ(k.initiation_step, 100);
    EXPECT_EQ(k.initiation_x, s.p.x[static_cast<std::size_t>(id(s, {4, 30}))]);
    EXPECT_EQ(k.initiation_y, s.p.y[static_cast<std::size_t>(id(s, {4, 30}))]);
    EXPECT_EQ(k.initiation_inclusion, -1);
    EXPECT_TRUE(std::isnan(k.initiation_angle));
    EXPECT_TRUE(std::isnan(k.initiation_distance));
    expect_groups_consistent(cp, in);
}

// A column of disks across the rows of an upright lattice, one disk per row, zig-zags by R (its
// centre-to-centre segments are at 60° to x): the simplification straightens it into a crack at
// 90° to the load, of tortuosity 1 (unsimplified: 60° and 2/√3). Ending on an even row, the
// chord runs through the even rows and the odd ones deviate by exactly the tolerance R (dropped);
// ending on an odd row, the crack leans by R over its height. Also after a rotation of
// everything, where rounding moves the exact deviation to either side of R.
TEST(CrackGeometry, ZigZagColumnAcrossTheRowsIsStraightened) {
    for (const std::int64_t rows : {41, 42}) {
        for (const double turn : {0.0, 0.3}) {
            Specimen s = lattice(20, rows, {turn, 0.0, 0.0});
            std::vector<Cell> column;
            for (std::int64_t r = 0; r < rows; ++r)
                column.push_back({r, 10});
            CrackInput in = rdef(s, at_step(column, 1));
            in.load_axis_x = std::cos(turn), in.load_axis_y = std::sin(turn);
            const CrackPattern cp = cdem::crack_pattern(s.p, s.b, in);
            ASSERT_EQ(cp.cracks.size(), 1u);
            const auto& k = cp.cracks[0];
            const std::string what =
                std::to_string(rows) + " rows, turned " + std::to_string(turn) + "\n" + path_of(k);
            EXPECT_EQ(k.path_x.size(), 2u) << what;
            EXPECT_NEAR(k.mean_angle, 90.0, 1.0) << what;
            EXPECT_LE(k.tortuosity, 1.05) << what;
            EXPECT_NEAR(k.length, centre_distance(s, column.front(), column.back()), 2.0 * R)
                << what;
        }
    }
}

// A row along the lattice's 60° direction: 60° to a load along x, 30° to a load along y, and 0°
// to a load along the row itself; straight in every case (the axis changes only the angle).
TEST(CrackGeometry, RowAlongSixtyDegreesGivesSixtyOrThirtyByLoadAxis) {
    Specimen s = lattice(30, 41);
    const std::vector<Cell> row = line({0, 0}, 60, 41);
    CrackInput in = rdef(s, at_step(row, 7));
    const double extent = centre_distance(s, row.front(), row.back());
    // signed: counter-clockwise from the axis, modulo 180° (an axis along −x is the axis along x)
    struct Case {
        double ax, ay, angle, signed_angle;
    };
    for (const Case& c : {Case{1.0, 0.0, 60.0, 60.0}, Case{0.0, 1.0, 30.0, -30.0},
                          Case{0.5, std::sqrt(3.0) / 2, 0.0, 0.0}, Case{-1.0, 0.0, 60.0, 60.0}}) {
        in.load_axis_x = c.ax, in.load_axis_y = c.ay;
        const CrackPattern cp = cdem::crack_pattern(s.p, s.b, in);
        ASSERT_EQ(cp.cracks.size(), 1u);
        const auto& k = cp.cracks[0];
        EXPECT_NEAR(k.mean_angle, c.angle, 1.0) << "axis " << c.ax << " " << c.ay << "\n"
                                                << path_of(k);
        EXPECT_NEAR(k.orientation, c.signed_angle, 1.0) << "axis " << c.ax << " " << c.ay;
        EXPECT_EQ(k.mean_angle, std::abs(k.orientation));
        EXPECT_LE(k.tortuosity, 1.05);
        EXPECT_NEAR(k.length, extent, 2.0 * R);
        // all disks failed in the same step: the lowest index starts
        EXPECT_EQ(k.disks.front(), id(s, row.front()));
        EXPECT_EQ(k.initiation_x, s.p.x[static_cast<std::size_t>(id(s, row.front()))]);
    }
}

// ---------------------------------------------------------------------------------------------
// Grouping

// Two rows ten rows apart are two cracks; the longer one is listed first although the shorter
// failed earlier; every failed disk and broken bond belongs to the crack of its row.
TEST(CrackGrouping, TwoRowsFarApartAreTwoCracksLargestFirst) {
    Specimen s = lattice(40, 21);
    std::vector<Cell> lower, upper;
    for (std::int64_t c = 5; c < 35; ++c)
        lower.push_back({5, c});
    for (std::int64_t c = 10; c < 30; ++c)
        upper.push_back({15, c});
    auto failures = at_step(lower, 50);
    for (const auto& f : at_step(upper, 10))
        failures.push_back(f);
    const CrackInput in = rdef(s, failures);
    const CrackPattern cp = cdem::crack_pattern(s.p, s.b, in);
    ASSERT_EQ(cp.cracks.size(), 2u);
    EXPECT_EQ(cp.cracks[0].disks.size(), 30u);
    EXPECT_EQ(cp.cracks[1].disks.size(), 20u);
    EXPECT_EQ(cp.cracks[0].initiation_step, 50);
    EXPECT_EQ(cp.cracks[1].initiation_step, 10);
    for (const Cell& c : lower)
        EXPECT_EQ(cp.disk_group[static_cast<std::size_t>(id(s, c))], 0);
    for (const Cell& c : upper)
        EXPECT_EQ(cp.disk_group[static_cast<std::size_t>(id(s, c))], 1);
    for (std::size_t k = 0; k < s.b.size(); ++k) {
        if (in.bond_broken_at[k] < 0)
            continue;
        const auto end =
            in.disk_failed_at[static_cast<std::size_t>(s.b.i[k])] >= 0 ? s.b.i[k] : s.b.j[k];
        EXPECT_EQ(cp.bond_group[k], cp.disk_group[static_cast<std::size_t>(end)]) << "bond " << k;
    }
    expect_groups_consistent(cp, in);
    EXPECT_NEAR(cp.cracks[0].mean_angle, 0.0, 1.0);
    EXPECT_NEAR(cp.cracks[1].mean_angle, 0.0, 1.0) << path_of(cp.cracks[1]);
}

// Two failed rows with one intact row between them are one crack (the disks between have lost
// their bonds on both sides: the material is cut through); with two intact rows between them
// the bonds between those rows hold, and they are two cracks.
TEST(CrackGrouping, OneIntactRowBetweenJoinsTwoRowsSplit) {
    for (const std::int64_t gap : {2, 3}) {
        Specimen s = lattice(30, 16);
        std::vector<Cell> cells;
        for (std::int64_t c = 5; c < 25; ++c)
            cells.push_back({5, c}), cells.push_back({5 + gap, c});
        const CrackInput in = rdef(s, at_step(cells, 1));
        const CrackPattern cp = cdem::crack_pattern(s.p, s.b, in);
        EXPECT_EQ(cp.cracks.size(), gap == 2 ? 1u : 2u) << "rows 5 and " << 5 + gap;
        expect_groups_consistent(cp, in);
    }
}

// failure.crack_link: rows three intact rows apart (3√3 R ≈ 5.2 R) are one crack when failed
// disks 6 R apart are linked, and stay two at four rows (6.9 R).
TEST(CrackGrouping, LinkDistanceJoinsRowsWithinIt) {
    for (const std::int64_t gap : {3, 4}) {
        Specimen s = lattice(30, 16);
        std::vector<Cell> cells;
        for (std::int64_t c = 5; c < 25; ++c)
            cells.push_back({4, c}), cells.push_back({4 + gap, c});
        CrackInput in = rdef(s, at_step(cells, 1));
        in.link_distance = 6.0 * R;
        const CrackPattern cp = cdem::crack_pattern(s.p, s.b, in);
        EXPECT_EQ(cp.cracks.size(), gap == 3 ? 1u : 2u) << "rows 4 and " << 4 + gap;
        expect_groups_consistent(cp, in);
    }
}

// A zig-zag of unbonded failed disks (amplitude 3 R, above the simplification's tolerance R,
// so the polyline keeps it) about the y axis: the axial mean orientation is 90° to a load along
// x, whatever the zig-zag (a mean of folded segment angles would read 90° − atan(2A/L)), and
// its tortuosity is 1/cos of the zig-zag angle.
TEST(CrackShape, ZigZagAboutADirectionAveragesToIt) {
    Particles p;
    const double amplitude = 3.0 * R, pitch = 8.0 * R;
    const int disks = 21;
    for (int k = 0; k < disks; ++k)
        p.add(k % 2 == 0 ? -amplitude : amplitude, k * pitch, R, 2500.0, 1.0);
    CrackInput in;
    for (int k = 0; k < disks; ++k)
        in.disk_failed_at.push_back(k);
    in.link_distance = 1.01 * std::hypot(2.0 * amplitude, pitch);
    const CrackPattern cp = cdem::crack_pattern(p, Bonds{}, in);
    ASSERT_EQ(cp.cracks.size(), 1u);
    const auto& k = cp.cracks[0];
    EXPECT_EQ(k.disks.size(), static_cast<std::size_t>(disks));
    EXPECT_NEAR(k.mean_angle, 90.0, 1e-9);
    const double segment = std::hypot(2.0 * amplitude, pitch);
    EXPECT_NEAR(k.length, (disks - 1) * segment, 1e-9 * k.length);
    EXPECT_NEAR(k.tortuosity, segment / pitch, 1e-9);
    EXPECT_EQ(k.initiation_step, 0);
    in.link_distance = 0.0; // unbonded and unlinked: each disk is its own crack
    EXPECT_EQ(cdem::crack_pattern(p, Bonds{}, in).cracks.size(), static_cast<std::size_t>(disks));
}

// A disk that failed with no bond at all is a crack of one point: no length, no direction.
TEST(CrackGrouping, LoneFailedDiskIsAPointCrack) {
    Particles p;
    p.add(0.0, 0.0, R, 2500.0, 1.0);
    p.add(0.1, 0.0, R, 2500.0, 1.0);
    CrackInput in;
    in.disk_failed_at = {-1, 3};
    const CrackPattern cp = cdem::crack_pattern(p, Bonds{}, in);
    ASSERT_EQ(cp.cracks.size(), 1u);
    const auto& k = cp.cracks[0];
    EXPECT_EQ(k.disks, std::vector<std::int32_t>{1});
    EXPECT_EQ(k.path_x.size(), 1u);
    EXPECT_EQ(k.length, 0.0);
    EXPECT_EQ(k.end_to_end, 0.0);
    EXPECT_TRUE(std::isnan(k.tortuosity));
    EXPECT_TRUE(std::isnan(k.mean_angle));
    EXPECT_EQ(k.initiation_x, 0.1);
    EXPECT_EQ(cp.disk_group, (std::vector<std::int32_t>{-1, 0}));

    in.disk_failed_at = {-1, -1};
    EXPECT_TRUE(cdem::crack_pattern(p, Bonds{}, in).cracks.empty());
}

// ---------------------------------------------------------------------------------------------
// Shape

// A V of two arms of 20 bonds along the lattice's 0° and 60° directions from one corner disk: an
// equilateral triangle's two sides over its third, tortuosity 2; the arms at 0° and 60° to the
// load weigh equally, mean angle 30°. The corner survives the simplification, the zig-zag
// between disks does not. A V at 0° and 120° (its folded angles 0° and 60° again): 2/√3.
TEST(CrackGeometry, VShapedCrackHasTheTortuosityOfItsGeometry) {
    for (const int second : {60, 120}) {
        Specimen s = lattice(50, 26);
        const Cell corner{3, second == 60 ? 8 : 25};
        const std::vector<Cell> a = line(corner, 0, 21), b = line(corner, second, 21);
        std::vector<Cell> cells = a;
        cells.insert(cells.end(), b.begin() + 1, b.end());
        const CrackInput in = rdef(s, at_step(cells, 1));
        const CrackPattern cp = cdem::crack_pattern(s.p, s.b, in);
        ASSERT_EQ(cp.cracks.size(), 1u);
        const auto& k = cp.cracks[0];
        const double arms =
            centre_distance(s, corner, a.back()) + centre_distance(s, corner, b.back());
        const double chord = centre_distance(s, a.back(), b.back());
        EXPECT_NEAR(chord, second == 60 ? 40.0 * R : 40.0 * std::sqrt(3.0) * R, 1e-9 * R);
        EXPECT_NEAR(k.tortuosity, arms / chord, 0.05 * arms / chord) << "V at " << second << "°";
        EXPECT_GT(k.tortuosity, 1.1);
        EXPECT_NEAR(k.length, arms, 4.0 * R);
        EXPECT_NEAR(k.mean_angle, 30.0, 2.0);
        EXPECT_EQ(k.path_x.size(), 3u) << "the two arms and nothing else\n" << path_of(k);
    }
}

// ---------------------------------------------------------------------------------------------
// Debonding and initiation sites

// The elder rule: a lone disk fails early far from where the crack starts; the crack then grows
// from its own origin along a row and, at its end, comes within failure.crack_link of the early
// disk, which joins it. The crack's initiation is where it grew from, not the precursor, which
// is still the earliest failure of the group; with the precursor failing after the row started
// it is absorbed the same way.
TEST(CrackInitiation, AbsorbedPrecursorIsNotTheOrigin) {
    for (const std::int64_t precursor_step : {1, 50}) {
        Specimen s = lattice(40, 12);
        std::vector<std::pair<Cell, std::int64_t>> failures;
        for (std::int64_t c = 5; c < 30; ++c) // the row grows from column 5 to 29
            failures.push_back({{5, c}, 10 + 10 * (c - 5)});
        // two rows up and two columns past the row's end (5.3 R from it): no bond path joins
        // them, the link distance does
        failures.push_back({{7, 31}, precursor_step});
        CrackInput in = rdef(s, failures);
        in.link_distance = 8.0 * R;
        const CrackPattern cp = cdem::crack_pattern(s.p, s.b, in);
        ASSERT_EQ(cp.cracks.size(), 1u);
        const auto& k = cp.cracks[0];
        const auto origin = static_cast<std::size_t>(id(s, {5, 5}));
        EXPECT_EQ(k.initiation_step, 10) << "precursor at step " << precursor_step;
        EXPECT_EQ(k.initiation_x, s.p.x[origin]);
        EXPECT_EQ(k.initiation_y, s.p.y[origin]);
        EXPECT_EQ(in.disk_failed_at[static_cast<std::size_t>(k.disks.front())],
                  std::min<std::int64_t>(precursor_step, 10));
        in.link_distance = 0.0; // unlinked, the precursor is its own crack
        EXPECT_EQ(cdem::crack_pattern(s.p, s.b, in).cracks.size(), 2u);
    }
}

// Every interface bond around a fibre broken, no disk failed: one crack of bonds alone. The
// debonding starts at the pole (on the load axis) or at the equator and spreads both ways round
// the fibre (each bond breaks later the farther its midpoint is, in polar angle, from the
// start); the initiation site is the first bond's midpoint, on the fibre (not on the decoy
// circle listed first), at the polar angle of that midpoint, within a disk of the fibre's edge.
TEST(CrackInitiation, DebondedRingStartsAtItsEarliestBond) {
    for (const double target : {0.0, 90.0}) {
        Specimen s{cdem::triangular_lattice({31, 35, R, 2500.0, 1.0}), {}, 31, 35};
        const Circle fibre{31.0 * R, 30.0 * R, 10.0 * R};
        const Circle decoy{200.0 * R, 30.0 * R, 10.0 * R};
        cdem::assign_fibre_phase(s.p, {fibre});
        cdem::add_beams(s.p, cdem::close_pairs(s.p, 0.01 * R), cdem::BeamMaterial{1e9, 0.5}, s.b);
        CrackInput in;
        in.disk_failed_at.assign(s.p.size(), -1);
        in.bond_broken_at.assign(s.b.size(), -1);
        in.inclusions = {decoy, fibre};
        // the interface bond whose midpoint's polar angle is nearest the target
        std::size_t first = s.b.size();
        double best = 1e9, mx = 0.0, my = 0.0;
        std::int64_t interface = 0;
        for (std::size_t k = 0; k < s.b.size(); ++k) {
            if (s.b.family[k] != cdem::BondFamily::interface)
                continue;
            ++interface;
            s.b.state[k] = cdem::BondState::broken;
            in.bond_broken_at[k] = 200 + static_cast<std::int64_t>(k);
            const auto i = static_cast<std::size_t>(s.b.i[k]),
                       j = static_cast<std::size_t>(s.b.j[k]);
            const double x = 0.5 * (s.p.x[i] + s.p.x[j]), y = 0.5 * (s.p.y[i] + s.p.y[j]);
            const double angle = std::abs(std::atan2(y - fibre.y, x - fibre.x)) * 180.0 / pi;
            if (std::abs(angle - target) < best)
                best = std::abs(angle - target), first = k, mx = x, my = y;
        }
        ASSERT_GT(interface, 40);
        const double start = std::atan2(my - fibre.y, mx - fibre.x);
        for (std::size_t k = 0; k < s.b.size(); ++k) {
            if (s.b.family[k] != cdem::BondFamily::interface || k == first)
                continue;
            const auto i = static_cast<std::size_t>(s.b.i[k]),
                       j = static_cast<std::size_t>(s.b.j[k]);
            const double x = 0.5 * (s.p.x[i] + s.p.x[j]), y = 0.5 * (s.p.y[i] + s.p.y[j]);
            const double gap = std::remainder(std::atan2(y - fibre.y, x - fibre.x) - start, 2 * pi);
            in.bond_broken_at[k] = 101 + static_cast<std::int64_t>(std::abs(gap) * 180.0 / pi);
        }
        in.bond_broken_at[first] = 100;
        const CrackPattern cp = cdem::crack_pattern(s.p, s.b, in);
        ASSERT_EQ(cp.cracks.size(), 1u);
        const auto& k = cp.cracks[0];
        EXPECT_TRUE(k.disks.empty());
        EXPECT_EQ(static_cast<std::int64_t>(k.bonds.size()), interface);
        EXPECT_EQ(k.bonds.front(), static_cast<std::int32_t>(first));
        EXPECT_EQ(k.initiation_step, 100);
        EXPECT_EQ(k.initiation_x, mx);
        EXPECT_EQ(k.initiation_y, my);
        EXPECT_EQ(k.initiation_inclusion, 1);
        const double d = std::hypot(mx - fibre.x, my - fibre.y);
        EXPECT_NEAR(k.initiation_distance, std::abs(d - fibre.radius), 1e-15);
        EXPECT_LT(k.initiation_distance, R);
        const double polar = std::atan2(my - fibre.y, mx - fibre.x) * 180.0 / pi;
        const double folded = std::min(std::abs(polar), 180.0 - std::abs(polar));
        EXPECT_NEAR(k.initiation_angle, folded, 1e-9);
        EXPECT_NEAR(k.initiation_angle, target, 6.0); // within one bond of the pole or equator
        // the debonded arc follows the fibre: most of its circumference
        EXPECT_GT(k.length, 1.5 * pi * fibre.radius);
        EXPECT_LT(k.length, 2.2 * pi * fibre.radius);
        expect_groups_consistent(cp, in);
    }
}

// Sites at 30°, 150°, −30° and 210° around a hole are the same site by symmetry of the load:
// all fold to 30° from the load axis along x, and to 60° from an axis along y. Signed, they keep
// their polar angle from the axis, in (−180°, 180°].
TEST(CrackInitiation, PolarAngleFoldsToTheFirstQuadrant) {
    const Circle hole{0.01, 0.02, 5.0 * R};
    Particles p;
    const std::vector<double> angles = {30.0, 150.0, -30.0, 210.0};
    for (const double a : angles)
        p.add(hole.x + 6.0 * R * std::cos(a * pi / 180.0),
              hole.y + 6.0 * R * std::sin(a * pi / 180.0), R, 2500.0, 1.0);
    CrackInput in;
    in.disk_failed_at = {1, 2, 3, 4};
    in.inclusions = {hole};
    for (const auto& [ax, ay, expected] :
         {std::tuple{1.0, 0.0, 30.0}, std::tuple{0.0, 1.0, 60.0}}) {
        in.load_axis_x = ax, in.load_axis_y = ay;
        const CrackPattern cp = cdem::crack_pattern(p, Bonds{}, in);
        ASSERT_EQ(cp.cracks.size(), 4u);
        for (std::size_t k = 0; k < 4; ++k) {
            const auto& c = cp.cracks[k];
            EXPECT_EQ(c.initiation_step, static_cast<std::int64_t>(k) + 1); // equal size: by step
            EXPECT_NEAR(c.initiation_angle, expected, 1e-9) << angles[k] << "°";
            const double axis = std::atan2(ay, ax) * 180.0 / pi;
            EXPECT_NEAR(c.initiation_polar_angle, std::remainder(angles[k] - axis, 360.0), 1e-9)
                << angles[k] << "°";
            EXPECT_EQ(c.initiation_inclusion, 0);
            EXPECT_NEAR(c.initiation_distance, R, 1e-15);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Invariance and determinism

// A V with a side branch and a second crack, moved rigidly together with the load axis and the
// fibre: length, end-to-end distance, tortuosity, mean angle and the initiation angle are
// properties of the crack, not of the frame. Once on an exact lattice (many equal distances:
// the ties must be broken the same way after rounding moved them), once on a jittered one.
TEST(CrackInvariance, RigidMotionLeavesTheGeometryUnchanged) {
    const Motion motion{0.7, 0.37, -0.21};
    for (const bool jitter : {false, true}) {
        auto build = [&](const Motion& m) {
            Specimen s{cdem::triangular_lattice({40, 30, R, 2500.0, 1.0}), {}, 40, 30};
            Random rng(cdem::test::test_seed(20250611));
            for (std::size_t k = 0; k < s.p.size(); ++k) {
                if (jitter) {
                    s.p.x[k] += rng.uniform(-0.1 * R, 0.1 * R);
                    s.p.y[k] += rng.uniform(-0.1 * R, 0.1 * R);
                }
                m.point(s.p.x[k], s.p.y[k]);
            }
            cdem::add_beams(s.p, cdem::close_pairs(s.p, 0.3 * R), cdem::BeamMaterial{1e9, 0.5},
                            s.b);
            std::vector<std::pair<Cell, std::int64_t>> failures;
            std::int64_t step = 10;
            for (const auto& c : line({4, 5}, 0, 18))
                failures.push_back({c, step++});
            for (const auto& c : line({5, 21}, 120, 15))
                failures.push_back({c, step++});
            for (const auto& c : line({11, 19}, 60, 6)) // a branch off the second arm
                failures.push_back({c, step++});
            for (const auto& c : line({24, 5}, 0, 10)) // another crack
                failures.push_back({c, 3});
            CrackInput in = rdef(s, failures);
            in.load_axis_x = 1.0, in.load_axis_y = 0.0;
            m.direction(in.load_axis_x, in.load_axis_y);
            Circle fibre{20.0 * R, 8.0 * R, 3.0 * R};
            m.point(fibre.x, fibre.y);
            in.inclusions = {fibre};
            return std::pair{s, in};
        };
        auto [s0, in0] = build({});
        auto [s1, in1] = build(motion);
        const CrackPattern a = cdem::crack_pattern(s0.p, s0.b, in0);
        const CrackPattern b = cdem::crack_pattern(s1.p, s1.b, in1);
        ASSERT_EQ(a.cracks.size(), 2u);
        ASSERT_EQ(b.cracks.size(), 2u);
        EXPECT_EQ(a.disk_group, b.disk_group);
        EXPECT_EQ(a.bond_group, b.bond_group);
        for (std::size_t k = 0; k < 2; ++k) {
            const auto &ca = a.cracks[k], &cb = b.cracks[k];
            const std::string what =
                (jitter ? "jittered, crack " : "exact, crack ") + std::to_string(k);
            EXPECT_EQ(ca.path_x.size(), cb.path_x.size()) << what;
            EXPECT_NEAR(cb.length, ca.length, 1e-9 * ca.length) << what;
            EXPECT_NEAR(cb.end_to_end, ca.end_to_end, 1e-9 * ca.end_to_end) << what;
            EXPECT_NEAR(cb.tortuosity, ca.tortuosity, 1e-9) << what;
            EXPECT_NEAR(cb.mean_angle, ca.mean_angle, 1e-9) << what;
            EXPECT_NEAR(cb.initiation_angle, ca.initiation_angle, 1e-9) << what;
            EXPECT_NEAR(cb.initiation_distance, ca.initiation_distance, 1e-12) << what;
            double x = ca.initiation_x, y = ca.initiation_y;
            motion.point(x, y);
            EXPECT_NEAR(cb.initiation_x, x, 1e-12) << what;
            EXPECT_NEAR(cb.initiation_y, y, 1e-12) << what;
        }
        // the branch makes the main crack a tree: its trunk is longer than one arm
        EXPECT_GT(a.cracks[0].tortuosity, 1.05);
    }
}

// A load axis of any length is a direction: (3, 0) and (1, 0) give the same bits.
TEST(CrackInvariance, LoadAxisIsADirection) {
    Specimen s = lattice(30, 20);
    CrackInput in = rdef(s, at_step(line({2, 3}, 60, 14), 5));
    const CrackPattern unit = cdem::crack_pattern(s.p, s.b, in);
    in.load_axis_x = 3.0;
    const CrackPattern scaled = cdem::crack_pattern(s.p, s.b, in);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(unit.cracks[0].mean_angle),
              std::bit_cast<std::uint64_t>(scaled.cracks[0].mean_angle));
}

void expect_identical(const cdem::Crack& a, const cdem::Crack& b) {
    auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
    auto all_bits = [&](const std::vector<double>& v) {
        std::vector<std::uint64_t> out;
        for (const double x : v)
            out.push_back(bits(x));
        return out;
    };
    EXPECT_EQ(a.disks, b.disks);
    EXPECT_EQ(a.bonds, b.bonds);
    EXPECT_EQ(all_bits(a.path_x), all_bits(b.path_x));
    EXPECT_EQ(all_bits(a.path_y), all_bits(b.path_y));
    for (const auto& [x, y] :
         {std::pair{a.length, b.length}, std::pair{a.end_to_end, b.end_to_end},
          std::pair{a.tortuosity, b.tortuosity}, std::pair{a.mean_angle, b.mean_angle},
          std::pair{a.initiation_x, b.initiation_x}, std::pair{a.initiation_y, b.initiation_y},
          std::pair{a.initiation_distance, b.initiation_distance},
          std::pair{a.initiation_angle, b.initiation_angle}})
        EXPECT_EQ(bits(x), bits(y));
    EXPECT_EQ(a.initiation_step, b.initiation_step);
    EXPECT_EQ(a.initiation_inclusion, b.initiation_inclusion);
}

// Random failures in a jittered lattice (many cracks of every size, with NaNs among them):
// the same input twice gives the same bits, and the result does not depend on a copy's
// allocation (nothing is keyed on addresses or hash order).
TEST(CrackDeterminism, SameInputSameBits) {
    Random rng(cdem::test::test_seed(20250612));
    Specimen s{cdem::triangular_lattice({40, 40, R, 2500.0, 1.0}), {}, 40, 40};
    for (std::size_t k = 0; k < s.p.size(); ++k) {
        s.p.x[k] += rng.uniform(-0.1 * R, 0.1 * R);
        s.p.y[k] += rng.uniform(-0.1 * R, 0.1 * R);
    }
    cdem::add_beams(s.p, cdem::close_pairs(s.p, 0.3 * R), cdem::BeamMaterial{1e9, 0.5}, s.b);
    std::vector<std::pair<Cell, std::int64_t>> failures;
    for (std::int64_t r = 0; r < 40; ++r)
        for (std::int64_t c = 0; c < (r % 2 ? 39 : 40); ++c)
            if (rng.uniform(0.0, 1.0) < 0.12)
                failures.push_back({{r, c}, static_cast<std::int64_t>(rng.uniform(0.0, 20.0))});
    CrackInput in = rdef(s, failures);
    // and some bonds broken alone (interface-like)
    for (std::size_t k = 0; k < s.b.size(); k += 97)
        if (in.bond_broken_at[k] < 0)
            in.bond_broken_at[k] = 25, s.b.state[k] = cdem::BondState::broken;
    in.inclusions = {{10.0 * R, 10.0 * R, 4.0 * R}, {50.0 * R, 40.0 * R, 6.0 * R}};
    const CrackPattern a = cdem::crack_pattern(s.p, s.b, in);
    const Specimen copy = s;
    const CrackInput in_copy = in;
    const CrackPattern b = cdem::crack_pattern(copy.p, copy.b, in_copy);
    ASSERT_GT(a.cracks.size(), 10u);
    ASSERT_EQ(a.cracks.size(), b.cracks.size());
    EXPECT_EQ(a.disk_group, b.disk_group);
    EXPECT_EQ(a.bond_group, b.bond_group);
    for (std::size_t k = 0; k < a.cracks.size(); ++k)
        expect_identical(a.cracks[k], b.cracks[k]);
    expect_groups_consistent(a, in);
    for (std::size_t k = 1; k < a.cracks.size(); ++k) // largest first
        EXPECT_GE(a.cracks[k - 1].disks.size(), a.cracks[k].disks.size());
}

// ---------------------------------------------------------------------------------------------
// Input checks

TEST(CrackInput, MalformedInputThrows) {
    Specimen s = lattice(5, 3);
    CrackInput in = rdef(s, {});
    EXPECT_TRUE(cdem::crack_pattern(s.p, s.b, in).cracks.empty());
    CrackInput bad = in;
    bad.disk_failed_at.pop_back();
    EXPECT_THROW(cdem::crack_pattern(s.p, s.b, bad), std::invalid_argument);
    bad = in;
    bad.bond_broken_at.push_back(-1);
    EXPECT_THROW(cdem::crack_pattern(s.p, s.b, bad), std::invalid_argument);
    bad = in;
    bad.bond_broken_at[0] = 4; // the store says intact
    EXPECT_THROW(cdem::crack_pattern(s.p, s.b, bad), std::invalid_argument);
    bad = in;
    bad.load_axis_x = 0.0, bad.load_axis_y = 0.0;
    EXPECT_THROW(cdem::crack_pattern(s.p, s.b, bad), std::invalid_argument);
    bad.load_axis_x = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(cdem::crack_pattern(s.p, s.b, bad), std::invalid_argument);
}

} // namespace
