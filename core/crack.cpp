#include "crack.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace cdem {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double tie = 1e-9; // relative: distances this close are equal (header, "Ties")
constexpr double degrees = 180.0 / std::numbers::pi;

// Union–find whose root is the lowest index of its set: the grouping does not depend on the
// order of the unions.
class UnionFind {
  public:
    explicit UnionFind(std::size_t n) : parent_(n) {
        for (std::size_t k = 0; k < n; ++k)
            parent_[k] = k;
    }
    std::size_t find(std::size_t k) {
        while (parent_[k] != k) {
            parent_[k] = parent_[parent_[k]]; // path halving
            k = parent_[k];
        }
        return k;
    }
    void unite(std::size_t a, std::size_t b) {
        a = find(a), b = find(b);
        if (a < b)
            parent_[b] = a;
        else if (b < a)
            parent_[a] = b;
    }

  private:
    std::vector<std::size_t> parent_;
};

double distance(double ax, double ay, double bx, double by) {
    const double dx = bx - ax, dy = by - ay;
    return std::sqrt(dx * dx + dy * dy);
}

// Angle between a direction (dx, dy) and the unit axis, folded to [0°, 90°]; NaN for a zero
// direction.
double folded_angle(double dx, double dy, double ax, double ay) {
    if (dx == 0.0 && dy == 0.0)
        return nan;
    return std::atan2(std::abs(ax * dy - ay * dx), std::abs(ax * dx + ay * dy)) * degrees;
}

// The angle of (dx, dy) counter-clockwise from the axis (ax, ay), in (−180°, 180°]; NaN for a
// zero vector.
double signed_angle(double dx, double dy, double ax, double ay) {
    if (dx == 0.0 && dy == 0.0)
        return nan;
    return std::atan2(ax * dy - ay * dx, ax * dx + ay * dy) * degrees;
}

// The lowest index whose value is within the relative tie of the largest (or smallest) value.
std::size_t first_near_max(const std::vector<double>& v) {
    const double m = *std::max_element(v.begin(), v.end());
    for (std::size_t k = 0; k < v.size(); ++k)
        if (v[k] >= m - tie * std::abs(m))
            return k;
    return 0;
}

struct Tree {
    std::vector<std::size_t> offset, neighbour; // CSR adjacency
    std::vector<double> weight;
};

// Euclidean minimum spanning tree by Prim's algorithm, O(n²), from point 0; ties to the lowest
// index (next point) and to the earliest tree point (parent).
Tree minimum_spanning_tree(const std::vector<double>& x, const std::vector<double>& y) {
    const std::size_t n = x.size();
    std::vector<double> key(n, inf);
    std::vector<std::size_t> parent(n, n);
    std::vector<char> in_tree(n, 0);
    key[0] = 0.0;
    for (std::size_t added = 0; added < n; ++added) {
        double m = inf;
        for (std::size_t v = 0; v < n; ++v)
            if (!in_tree[v])
                m = std::min(m, key[v]);
        std::size_t u = n;
        for (std::size_t v = 0; v < n && u == n; ++v)
            if (!in_tree[v] && key[v] <= m + tie * m)
                u = v;
        in_tree[u] = 1;
        for (std::size_t v = 0; v < n; ++v) {
            if (in_tree[v])
                continue;
            const double d = distance(x[u], y[u], x[v], y[v]);
            if (d < key[v] * (1.0 - tie)) { // inf stays inf
                key[v] = d;
                parent[v] = u;
            }
        }
    }
    Tree t;
    t.offset.assign(n + 1, 0);
    for (std::size_t v = 1; v < n; ++v)
        ++t.offset[v + 1], ++t.offset[parent[v] + 1];
    for (std::size_t v = 0; v < n; ++v)
        t.offset[v + 1] += t.offset[v];
    t.neighbour.resize(t.offset[n]);
    t.weight.resize(t.offset[n]);
    std::vector<std::size_t> fill(t.offset.begin(), t.offset.end() - 1);
    for (std::size_t v = 0; v < n; ++v) { // v in index order: the adjacency is deterministic
        if (parent[v] == n)
            continue;
        const std::size_t u = parent[v];
        t.neighbour[fill[v]] = u, t.weight[fill[v]++] = key[v];
        t.neighbour[fill[u]] = v, t.weight[fill[u]++] = key[v];
    }
    return t;
}

// Tree distances from s, and each point's predecessor on its path to s.
void sweep(const Tree& t, std::size_t s, std::vector<double>& dist,
           std::vector<std::size_t>& prev) {
    const std::size_t n = t.offset.size() - 1;
    dist.assign(n, 0.0);
    prev.assign(n, n);
    std::vector<std::size_t> stack{s};
    while (!stack.empty()) {
        const std::size_t u = stack.back();
        stack.pop_back();
        for (std::size_t e = t.offset[u]; e < t.offset[u + 1]; ++e) {
            const std::size_t v = t.neighbour[e];
            if (v == prev[u])
                continue;
            prev[v] = u;
            dist[v] = dist[u] + t.weight[e];
            stack.push_back(v);
        }
    }
}

// Douglas–Peucker on the path (x, y): keeps the ends and every point farther than tol from the
// chord of its span (to the segment, not the line, so that a path folding back is kept).
std::vector<std::size_t> simplify(const std::vector<double>& x, const std::vector<double>& y,
                                  double tol) {
    const std::size_t n = x.size();
    std::vector<char> keep(n, 0);
    if (n == 0)
        return {};
    keep.front() = keep.back() = 1;
    std::vector<std::pair<std::size_t, std::size_t>> spans;
    if (n > 2)
        spans.emplace_back(0, n - 1);
    std::vector<double> d;
    while (!spans.empty()) {
        const auto [lo, hi] = spans.back();
        spans.pop_back();
        if (hi - lo < 2)
            continue;
        const double sx = x[hi] - x[lo], sy = y[hi] - y[lo];
        const double s2 = sx * sx + sy * sy;
        d.clear();
        for (std::size_t k = lo + 1; k < hi; ++k) {
            const double px = x[k] - x[lo], py = y[k] - y[lo];
            const double t = s2 > 0.0 ? std::clamp((px * sx + py * sy) / s2, 0.0, 1.0) : 0.0;
            const double ex = px - t * sx, ey = py - t * sy;
            d.push_back(std::sqrt(ex * ex + ey * ey));
        }
        const std::size_t far = lo + 1 + first_near_max(d);
        if (d[far - lo - 1] > tol + tie * tol) {
            keep[far] = 1;
            spans.emplace_back(lo, far);
            spans.emplace_back(far, hi);
        }
    }
    std::vector<std::size_t> out;
    for (std::size_t k = 0; k < n; ++k)
        if (keep[k])
            out.push_back(k);
    return out;
}

struct Group {
    std::vector<std::int32_t> disks, bonds;
    std::size_t seed = 0; // element (disk k is k, bond k is n + k) where the crack began to grow
};

Crack measure(const Particles& p, const Bonds& b, const CrackInput& in, const Group& g, double ax,
              double ay) {
    Crack c;
    c.disks = g.disks;
    c.bonds = g.bonds;
    auto by_step = [](const std::vector<std::int64_t>& step) {
        return [s = &step](std::int32_t l, std::int32_t r) {
            const auto sl = (*s)[static_cast<std::size_t>(l)];
            const auto sr = (*s)[static_cast<std::size_t>(r)];
            return sl != sr ? sl < sr : l < r;
        };
    };
    std::sort(c.disks.begin(), c.disks.end(), by_step(in.disk_failed_at));
    std::sort(c.bonds.begin(), c.bonds.end(), by_step(in.bond_broken_at));

    // crack points: failed disks' centres, then the midpoints of broken bonds with no failed end
    // (a bond RDEF broke with its disk is represented by the disk); and the group's disks (failed
    // ones and the ends of its bonds), whose mean radius is the simplification's tolerance
    auto failed = [&](std::int32_t d) {
        return in.disk_failed_at[static_cast<std::size_t>(d)] >= 0;
    };
    auto midpoint = [&](std::int32_t k, double& x, double& y) {
        const auto i = static_cast<std::size_t>(b.i[static_cast<std::size_t>(k)]);
        const auto j = static_cast<std::size_t>(b.j[static_cast<std::size_t>(k)]);
        x = 0.5 * (p.x[i] + p.x[j]);
        y = 0.5 * (p.y[i] + p.y[j]);
    };
    std::vector<double> px, py;
    std::vector<std::int32_t> members = c.disks;
    for (const std::int32_t k : c.disks) {
        px.push_back(p.x[static_cast<std::size_t>(k)]);
        py.push_back(p.y[static_cast<std::size_t>(k)]);
    }
    for (const std::int32_t k : c.bonds) {
        const std::int32_t i = b.i[static_cast<std::size_t>(k)],
                           j = b.j[static_cast<std::size_t>(k)];
        members.push_back(i);
        members.push_back(j);
        if (failed(i) || failed(j))
            continue;
        double x, y;
        midpoint(k, x, y);
        px.push_back(x);
        py.push_back(y);
    }
    std::sort(members.begin(), members.end());
    members.erase(std::unique(members.begin(), members.end()), members.end());
    double radius_sum = 0.0;
    for (const std::int32_t k : members)
        radius_sum += p.radius[static_cast<std::size_t>(k)];
    const double tolerance = radius_sum / static_cast<double>(members.size());

    // trunk of the MST: two sweeps
    const Tree tree = minimum_spanning_tree(px, py);
    std::vector<double> dist;
    std::vector<std::size_t> prev;
    sweep(tree, 0, dist, prev);
    const std::size_t a = first_near_max(dist);
    sweep(tree, a, dist, prev);
    const std::size_t far = first_near_max(dist);
    std::vector<double> tx, ty;
    for (std::size_t v = far; v != px.size(); v = prev[v])
        tx.push_back(px[v]), ty.push_back(py[v]);
    std::reverse(tx.begin(), tx.end());
    std::reverse(ty.begin(), ty.end());

    for (const std::size_t k : simplify(tx, ty, tolerance))
        c.path_x.push_back(tx[k]), c.path_y.push_back(ty[k]);

    // mean orientation: the length-weighted mean of the doubled segment angles (axial data)
    c.length = 0.0;
    double cos2 = 0.0, sin2 = 0.0;
    for (std::size_t k = 0; k + 1 < c.path_x.size(); ++k) {
        const double dx = c.path_x[k + 1] - c.path_x[k], dy = c.path_y[k + 1] - c.path_y[k];
        const double l = std::sqrt(dx * dx + dy * dy);
        c.length += l;
        if (l > 0.0) {
            // the segment's angle to the load axis, signed: cos and sin of its double
            const double along = (dx * ax + dy * ay) / l, across = (dy * ax - dx * ay) / l;
            cos2 += l * (along * along - across * across);
            sin2 += l * 2.0 * along * across;
        }
    }
    c.end_to_end = distance(c.path_x.front(), c.path_y.front(), c.path_x.back(), c.path_y.back());
    c.tortuosity = c.end_to_end > 0.0 ? c.length / c.end_to_end : nan;
    const double resultant = std::sqrt(cos2 * cos2 + sin2 * sin2);
    c.orientation = c.length > 0.0 && resultant > tie * c.length
                        ? 0.5 * std::atan2(sin2, cos2) * 180.0 / std::numbers::pi
                        : nan;
    if (c.orientation == -90.0) // atan2 gives −180° for a crack exactly across: keep (−90, 90]
        c.orientation = 90.0;
    c.mean_angle = std::abs(c.orientation);

    // initiation: the element the crack grew from (crack_pattern's elder rule)
    if (g.seed < p.size()) {
        c.initiation_step = in.disk_failed_at[g.seed];
        c.initiation_x = p.x[g.seed], c.initiation_y = p.y[g.seed];
    } else {
        const auto k = static_cast<std::int32_t>(g.seed - p.size());
        c.initiation_step = in.bond_broken_at[static_cast<std::size_t>(k)];
        midpoint(k, c.initiation_x, c.initiation_y);
    }
    c.initiation_inclusion = -1;
    c.initiation_distance = nan;
    c.initiation_angle = nan;
    c.initiation_polar_angle = nan;
    for (std::size_t k = 0; k < in.inclusions.size(); ++k) {
        const Circle& f = in.inclusions[k];
        const double e = std::abs(distance(f.x, f.y, c.initiation_x, c.initiation_y) - f.radius);
        if (c.initiation_inclusion < 0 || e < c.initiation_distance) {
            c.initiation_inclusion = static_cast<std::int32_t>(k);
            c.initiation_distance = e;
            c.initiation_angle = folded_angle(c.initiation_x - f.x, c.initiation_y - f.y, ax, ay);
            c.initiation_polar_angle =
                signed_angle(c.initiation_x - f.x, c.initiation_y - f.y, ax, ay);
        }
    }
    return c;
}

} // namespace

CrackPattern crack_pattern(const Particles& p, const Bonds& b, const CrackInput& in) {
    const std::size_t n = p.size(), m = b.size();
    if (in.disk_failed_at.size() != n)
        throw std::invalid_argument("crack_pattern: disk_failed_at has " +
                                    std::to_string(in.disk_failed_at.size()) + " entries for " +
                                    std::to_string(n) + " disks");
    if (in.bond_broken_at.size() != m)
        throw std::invalid_argument("crack_pattern: bond_broken_at has " +
                                    std::to_string(in.bond_broken_at.size()) + " entries for " +
                                    std::to_string(m) + " bonds");
    for (std::size_t k = 0; k < m; ++k)
        if ((in.bond_broken_at[k] >= 0) != (b.state[k] == BondState::broken))
            throw std::invalid_argument(
                "crack_pattern: bond " + std::to_string(k) + " is " +
                (b.state[k] == BondState::broken ? "broken" : "intact") +
                " but bond_broken_at = " + std::to_string(in.bond_broken_at[k]));
    const double norm =
        std::sqrt(in.load_axis_x * in.load_axis_x + in.load_axis_y * in.load_axis_y);
    if (!(norm > 0.0) || !std::isfinite(norm))
        throw std::invalid_argument("crack_pattern: the load axis (" +
                                    std::to_string(in.load_axis_x) + ", " +
                                    std::to_string(in.load_axis_y) + ") has no direction");
    const double ax = in.load_axis_x / norm, ay = in.load_axis_y / norm;

    // elements: disk k is k, bond k is n + k
    auto failed = [&](std::size_t k) { return in.disk_failed_at[k] >= 0; };
    UnionFind uf(n + m);
    // every union, kept as an edge for the growth history below
    std::vector<std::pair<std::size_t, std::size_t>> links;
    auto link = [&](std::size_t a, std::size_t c) {
        uf.unite(a, c);
        links.emplace_back(a, c);
    };
    std::vector<std::size_t> first_bond(n, m); // first broken bond seen at each disk
    for (std::size_t k = 0; k < m; ++k) {
        if (in.bond_broken_at[k] < 0)
            continue;
        for (const std::int32_t end : {b.i[k], b.j[k]}) {
            const auto d = static_cast<std::size_t>(end);
            if (failed(d))
                link(n + k, d);
            if (first_bond[d] == m)
                first_bond[d] = k;
            else
                link(n + k, n + first_bond[d]);
        }
    }

    // failed disks within link_distance of each other: a cell list of that side
    if (in.link_distance > 0.0) {
        const double h = in.link_distance;
        std::vector<std::size_t> ids;
        for (std::size_t k = 0; k < n; ++k)
            if (failed(k))
                ids.push_back(k);
        double x0 = inf, y0 = inf;
        for (const std::size_t k : ids)
            x0 = std::min(x0, p.x[k]), y0 = std::min(y0, p.y[k]);
        std::map<std::pair<std::int64_t, std::int64_t>, std::vector<std::size_t>> cells;
        auto cell_of = [&](std::size_t k) {
            return std::pair{static_cast<std::int64_t>(std::floor((p.x[k] - x0) / h)),
                             static_cast<std::int64_t>(std::floor((p.y[k] - y0) / h))};
        };
        for (const std::size_t k : ids)
            cells[cell_of(k)].push_back(k);
        for (const std::size_t k : ids) {
            const auto [cx, cy] = cell_of(k);
            for (std::int64_t dx = -1; dx <= 1; ++dx)
                for (std::int64_t dy = -1; dy <= 1; ++dy) {
                    const auto it = cells.find({cx + dx, cy + dy});
                    if (it == cells.end())
                        continue;
                    for (const std::size_t j : it->second)
                        if (j > k && distance(p.x[k], p.y[k], p.x[j], p.y[j]) <= h)
                            link(k, j);
                }
        }
    }

    // groups, numbered by their lowest element (their root)
    constexpr std::size_t none = std::numeric_limits<std::size_t>::max();
    std::vector<Group> groups;
    std::vector<std::size_t> group_of_root(n + m, none);
    auto group_of = [&](std::size_t e) -> Group& {
        const std::size_t r = uf.find(e);
        if (group_of_root[r] == none) {
            group_of_root[r] = groups.size();
            groups.emplace_back();
        }
        return groups[group_of_root[r]];
    };
    for (std::size_t k = 0; k < n; ++k)
        if (failed(k))
            group_of(k).disks.push_back(static_cast<std::int32_t>(k));
    for (std::size_t k = 0; k < m; ++k)
        if (in.bond_broken_at[k] >= 0)
            group_of(n + k).bonds.push_back(static_cast<std::int32_t>(k));

    // Where each crack began to grow: replay the links in the order they appeared (a link exists
    // from the later of its two elements' steps) and, when two clusters meet, keep the seed of
    // the larger one (more failed disks, then more broken bonds, then the earlier seed): the
    // "elder rule" of merging clusters. A lone early failure that a growing crack later absorbs
    // is a precursor, not the crack's origin.
    std::vector<std::int64_t> time(n + m);
    for (std::size_t k = 0; k < n; ++k)
        time[k] = in.disk_failed_at[k];
    for (std::size_t k = 0; k < m; ++k)
        time[n + k] = in.bond_broken_at[k];
    auto active = [&](const std::pair<std::size_t, std::size_t>& e) {
        return std::max(time[e.first], time[e.second]);
    };
    std::sort(links.begin(), links.end(), [&](const auto& l, const auto& r) {
        return active(l) != active(r) ? active(l) < active(r) : l < r;
    });
    struct Cluster {
        std::int64_t disks, bonds;
        std::size_t seed;
    };
    std::vector<Cluster> cluster(n + m);
    for (std::size_t e = 0; e < n + m; ++e)
        cluster[e] = {e < n ? 1 : 0, e < n ? 0 : 1, e};
    UnionFind growth(n + m);
    auto older = [&](std::size_t a, std::size_t c) {
        return time[a] != time[c] ? time[a] < time[c] : a < c;
    };
    for (const auto& [a, c] : links) {
        const std::size_t ra = growth.find(a), rc = growth.find(c);
        if (ra == rc)
            continue;
        const Cluster &ka = cluster[ra], &kc = cluster[rc];
        const bool a_wins = ka.disks != kc.disks   ? ka.disks > kc.disks
                            : ka.bonds != kc.bonds ? ka.bonds > kc.bonds
                                                   : older(ka.seed, kc.seed);
        const Cluster merged{ka.disks + kc.disks, ka.bonds + kc.bonds, a_wins ? ka.seed : kc.seed};
        growth.unite(ra, rc);
        cluster[growth.find(ra)] = merged;
    }
    for (Group& g : groups) {
        const std::size_t e = g.disks.empty() ? n + static_cast<std::size_t>(g.bonds.front())
                                              : static_cast<std::size_t>(g.disks.front());
        g.seed = cluster[growth.find(e)].seed;
    }

    std::vector<Crack> cracks;
    cracks.reserve(groups.size());
    for (const Group& g : groups)
        cracks.push_back(measure(p, b, in, g, ax, ay));

    // largest first; disks and bonds of a group are listed in index order in `groups`
    std::vector<std::size_t> order(cracks.size());
    for (std::size_t k = 0; k < order.size(); ++k)
        order[k] = k;
    auto lowest = [](const std::vector<std::int32_t>& v) {
        return v.empty() ? std::numeric_limits<std::int32_t>::max() : v.front();
    };
    std::sort(order.begin(), order.end(), [&](std::size_t l, std::size_t r) {
        const Crack &cl = cracks[l], &cr = cracks[r];
        if (cl.disks.size() != cr.disks.size())
            return cl.disks.size() > cr.disks.size();
        if (cl.bonds.size() != cr.bonds.size())
            return cl.bonds.size() > cr.bonds.size();
        if (cl.initiation_step != cr.initiation_step)
            return cl.initiation_step < cr.initiation_step;
        if (lowest(groups[l].disks) != lowest(groups[r].disks))
            return lowest(groups[l].disks) < lowest(groups[r].disks);
        return lowest(groups[l].bonds) < lowest(groups[r].bonds);
    });

    CrackPattern out;
    out.disk_group.assign(n, -1);
    out.bond_group.assign(m, -1);
    out.cracks.reserve(cracks.size());
    for (const std::size_t k : order) {
        const auto id = static_cast<std::int32_t>(out.cracks.size());
        for (const std::int32_t d : cracks[k].disks)
            out.disk_group[static_cast<std::size_t>(d)] = id;
        for (const std::int32_t e : cracks[k].bonds)
            out.bond_group[static_cast<std::size_t>(e)] = id;
        out.cracks.push_back(std::move(cracks[k]));
    }
    return out;
}

} // namespace cdem
