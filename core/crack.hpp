// The crack geometry of a failed specimen (MODEL.md §9): the failed disks and broken bonds grouped
// into cracks, each crack's polyline, length, tortuosity, mean angle to the load axis, and its
// initiation site (position, and angle on the nearest inclusion). A pure function of the final
// positions and the failure record: no I/O, no threads, no randomness; the same input gives the
// same bits, and a rigid motion of the positions together with the load axis and the inclusions
// leaves every length and angle unchanged (to rounding).
//
// Definitions, and why:
// - Crack elements are the failed disks (RDEF) and the broken bonds (RDEF or the interface law).
//   Groups are the connected components of these elements: a broken bond is connected to the
//   other broken bonds of its two end disks, and to an end disk if that disk failed. RDEF fails a
//   disk and breaks all its bonds, so two failed disks one intact disk apart are one crack (the
//   disk between them has lost its bonds on both sides: the material between them is cut), while
//   two intact rows apart they stay two cracks. A group of broken bonds with no failed disk is a
//   crack too: debonding along a fibre, or a crack the interface law opened. With
//   link_distance > 0, failed disks whose centres are that close are joined as well: a crack
//   in a random packing skips a disk or two where an intact disk bridges it, and stays one
//   crack (the failure run passes failure.crack_link mean diameters). Union–find whose root is
//   always the lowest element index, so the grouping does not depend on the visit order.
// - Crack points: each failed disk's centre, and the midpoint of each broken bond with no failed
//   end (debonding, or a bond the interface law broke), at the current positions (p.x, p.y). A
//   bond with a failed end is represented by that disk: RDEF breaks all ~6 bonds of a failed
//   disk, and their midpoints, a star of radius R around each centre, carry no direction of the
//   crack; at the crack's ends they made the trunk overshoot and hook sideways (a straight row
//   of 41 disks measured 1.2° off its direction, 2.2 R too long, with its last segment folding
//   back, which no simplification removes). Points are numbered disks first, then bonds, each in
//   failure order (step, then index); this numbering breaks every tie below, so it depends on
//   the record, not on positions.
// - Polyline: the trunk of the Euclidean minimum spanning tree of the group's points, i.e. its
//   longest path (tree distances, two sweeps: the farthest point a from point 0, then the
//   farthest point b from a; the polyline runs from a to b), simplified by Douglas–Peucker with
//   tolerance one mean radius of the group's disks (its failed disks and the end disks of its
//   broken bonds). The MST follows the crack through its points without closing loops; its
//   trunk is the main path, without side branches; the simplification removes the zig-zag
//   between disk centres, an artefact of the discretisation that would otherwise count as
//   length and angle (a column of disks across a triangular lattice's rows zig-zags by R at 30°
//   to the column: unsimplified, it measures a tortuosity of 2/√3 and 60° to a load across the
//   column instead of 90°). Prim's algorithm in O(n²) time and O(n) memory per group: cracks
//   hold at most a few thousand points (a group of 10⁴ points takes about 0.2 s); a
//   Delaunay-based EMST is the upgrade if shattered specimens ever need it.
// - Ties: a regular lattice has many exactly equal distances, which rounding turns into
//   arbitrary orders after a rotation. Every comparison of distances (the next MST point, an MST
//   parent, the farthest point of a sweep, the farthest point and the tolerance of
//   Douglas–Peucker) treats values within a relative 1e-9 as equal and takes the lowest point
//   index (the first in path order for Douglas–Peucker; a point at the tolerance is dropped: the
//   zig-zag of a lattice column deviates by exactly R), so the trees, trunks and polylines of a
//   lattice do not change under a rigid motion.
// - length: the simplified polyline's length; end_to_end: the distance between its ends;
//   tortuosity = length / end_to_end (1 for a straight crack; NaN when end_to_end = 0: a single
//   point). mean_angle: the mean orientation of the segments as axial data (a crack has no
//   direction), ½ atan2(Σ l sin 2φ, Σ l cos 2φ) with φ each segment's angle to the load axis
//   and l its length, folded to [0°, 90°] (0° along the load, 90° across it, the opening mode-I
//   crack of tension). The doubled angles make a zig-zag about a direction average to that
//   direction (its zig-zag is the tortuosity), where a mean of folded angles would tilt it
//   (segments at 90° ± 25° would average 65°). NaN for a zero-length polyline, or when the
//   doubled angles cancel (an L of equal arms across and along the load).
// - Initiation: where the crack began to grow. The links of the grouping are replayed in the
//   order they appeared (a link exists from the later step of its two elements); when two
//   clusters meet, the merged one keeps the origin of the larger (more failed disks, then more
//   broken bonds, then the earlier origin, then the lower element: disks before bonds, a disk
//   failing in the step its bonds break being their cause), the "elder rule" of merging
//   clusters. A lone early failure that a growing crack absorbs later (scattered damage ahead
//   of the crack, within failure.crack_link) is a precursor, not the crack's origin: it is still
//   the group's earliest element, first in `disks`. Its site is the disk's centre or the bond's
//   midpoint. The inclusion (fibre, or hole) whose edge is nearest to the site, |d − r| with d the
//   distance from its centre, ties to the lowest index, gives initiation_distance = |d − r| and
//   initiation_angle = the polar angle of the site around its centre to the load axis, folded to
//   [0°, 90°] (0 = the pole on the load axis, where the interface's radial stress peaks around a
//   stiff fibre; 90 = the equator, where the hoop stress peaks at a hole); NaN if the site is at
//   the centre. With no inclusion given: initiation_inclusion = −1, distance and angle NaN.
// - Order of the cracks: largest first (most failed disks, then most broken bonds, then earliest
//   initiation step, then the lowest failed-disk index, then the lowest bond index), a total
//   order, so cracks[0] is the main crack.
#pragma once

#include "bonds.hpp"
#include "geometry.hpp"
#include "particles.hpp"

#include <cstdint>
#include <vector>

namespace cdem {

// What failed, and when.
struct CrackInput {
    std::vector<std::int64_t> disk_failed_at;    // per disk: step of its RDEF failure, −1 intact
    std::vector<std::int64_t> bond_broken_at;    // per bond: step it broke, −1 intact; must agree
                                                 // with bonds.state (≥ 0 exactly when broken)
    double load_axis_x = 1.0, load_axis_y = 0.0; // direction of the load axis (normalised here)
    std::vector<Circle> inclusions;              // fibres, or holes, to place initiation sites on
    // Failed disks whose centres are at most this far apart belong to one crack [m] (0: the bond
    // topology alone), so that a crack which skips a disk or two (bridging) stays one crack.
    double link_distance = 0.0;
};

struct Crack {
    std::vector<std::int32_t> disks;    // failed disks of the group, in failure order (step, index)
    std::vector<std::int32_t> bonds;    // broken bonds of the group, same order
    std::vector<double> path_x, path_y; // the simplified polyline, from trunk end a to b [m]
    double length;                      // polyline length [m]
    double end_to_end;                  // distance between the polyline's ends [m]
    double tortuosity;                  // length / end_to_end; NaN if end_to_end = 0
    double mean_angle;  // [°] length-weighted mean angle of the segments to the load axis, folded
                        // to [0, 90] (90 = across the load); NaN for a zero-length polyline
    double orientation; // [°] the same mean orientation signed, in (−90, 90]: counter-clockwise
                        // from the load axis (axial data: θ and θ ± 180° are one orientation),
                        // what circular statistics across realisations need
    std::int64_t initiation_step;      // when the crack began to grow (its origin, header)
    double initiation_x, initiation_y; // that disk's centre, or that bond's midpoint [m]
    std::int32_t initiation_inclusion; // inclusion whose edge is nearest the site; −1: none given
    double initiation_distance;        // |d − r| from that inclusion's edge [m]; NaN if none
    double initiation_angle; // [°] polar angle of the site around that inclusion's centre from
                             // the load axis, folded to [0, 90] (0 = pole on the axis, 90 =
                             // equator); NaN with no inclusion, or a site at its centre
    double initiation_polar_angle; // [°] that polar angle signed, in (−180, 180], counter-
                                   // clockwise from the load axis; NaN where initiation_angle is
};

struct CrackPattern {
    std::vector<Crack> cracks;            // largest first; cracks[0] is the main crack
    std::vector<std::int32_t> disk_group; // per disk: its crack if it failed, else −1 (an intact
                                          // disk at the end of broken bonds is on no crack)
    std::vector<std::int32_t> bond_group; // per bond: its crack if broken, else −1
};

// Throws std::invalid_argument if disk_failed_at or bond_broken_at does not have one entry per
// disk or bond, if bond_broken_at disagrees with b.state, or if the load axis is zero or not
// finite.
CrackPattern crack_pattern(const Particles& p, const Bonds& b, const CrackInput& in);

} // namespace cdem
