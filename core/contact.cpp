#include "contact.hpp"

#include "bonding.hpp"
#include "lanes.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

namespace cdem {

double mean_axial_stiffness(const Bonds& b) {
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < b.size(); ++k) {
        if (b.state[k] != BondState::intact)
            continue;
        sum += b.axial_stiffness[k]; // E S/L0
        ++n;
    }
    return n ? sum / static_cast<double>(n) : 0.0;
}

double stable_contact_time_step(const Particles& p, const ContactLaw& law, double safety) {
    double m_min = std::numeric_limits<double>::infinity();
    for (double m : p.mass)
        m_min = std::min(m_min, m);
    if (p.size() == 0 || law.normal_stiffness <= 0.0)
        return std::numeric_limits<double>::infinity();
    double bound = std::sqrt(m_min / law.normal_stiffness);
    const double kt = law.tangential_ratio * law.normal_stiffness;
    if (law.friction > 0.0 && kt > 0.0)
        bound = std::min(bound, std::sqrt(m_min / (3.0 * kt)));
    return safety * bound;
}

Contacts make_contacts(const Particles& p, double skin_in_mean_radii) {
    Contacts c;
    c.skin = skin_in_mean_radii * mean_radius(p);
    return c;
}

namespace {

std::size_t count_intact(const Bonds& b) {
    std::size_t n = 0;
    for (const auto s : b.state)
        n += s == BondState::intact ? 1 : 0;
    return n;
}

// Intact-bond partners of each disk with a larger id, as compressed rows: partners of a are
// bonded[bonded_start[a] .. bonded_start[a+1]).
void bonded_partners(const Bonds& b, std::size_t n, std::vector<std::int32_t>& start,
                     std::vector<std::int32_t>& partners) {
    start.assign(n + 1, 0);
    for (std::size_t k = 0; k < b.size(); ++k)
        if (b.state[k] == BondState::intact)
            ++start[static_cast<std::size_t>(std::min(b.i[k], b.j[k])) + 1];
    for (std::size_t a = 1; a <= n; ++a)
        start[a] += start[a - 1];
    partners.resize(static_cast<std::size_t>(start[n]));
    std::vector<std::int32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t k = 0; k < b.size(); ++k)
        if (b.state[k] == BondState::intact) {
            const auto lo = static_cast<std::size_t>(std::min(b.i[k], b.j[k]));
            partners[static_cast<std::size_t>(fill[lo]++)] = std::max(b.i[k], b.j[k]);
        }
}

bool within(const Particles& p, std::size_t a, std::size_t b, double max_gap) {
    const double dx = p.x[b] - p.x[a], dy = p.y[b] - p.y[a];
    const double reach = p.radius[a] + p.radius[b] + max_gap;
    return dx * dx + dy * dy < reach * reach;
}

} // namespace

std::vector<std::pair<std::int32_t, std::int32_t>>
contact_candidates_brute_force(const Particles& p, const Bonds& b, double max_gap) {
    std::vector<std::int32_t> start, partners;
    bonded_partners(b, p.size(), start, partners);
    std::vector<std::pair<std::int32_t, std::int32_t>> out;
    for (std::size_t a = 0; a < p.size(); ++a)
        for (std::size_t c = a + 1; c < p.size(); ++c) {
            if (!within(p, a, c, max_gap))
                continue;
            const auto first = partners.begin() + start[a], last = partners.begin() + start[a + 1];
            if (std::find(first, last, static_cast<std::int32_t>(c)) == last)
                out.emplace_back(static_cast<std::int32_t>(a), static_cast<std::int32_t>(c));
        }
    return out;
}

// The cell list: cells of side 2 R_max + skin (so every candidate of a disk is in the 3 × 3 cells
// around its own), laid on the bounding box of the centres. When that grid has at most 2N cells
// (any specimen, even cracked), a cell's bucket is its row-major index; when it would be sparse
// (debris flown far away), cells are hashed into 2N buckets instead, so memory and time stay O(N)
// whatever the spread. A bucket may then hold disks of several cells: the distance test rejects
// them, and a disk visits each distinct bucket of its 9 cells once, so no pair is found twice.
// Disk ids are counting-sorted by bucket (ascending within a bucket); each disk's new pairs are
// sorted by j, so the list comes out sorted by (i, j) with no global sort.
void build_contacts(Contacts& c, const Particles& p, const Bonds& b) {
    const std::size_t n = p.size();
    auto& s = c.scratch;
    s.new_i.clear();
    s.new_j.clear();
    if (n >= 2) {
        const auto [xmin, xmax, ymin, ymax, rmax] = disk_extent(p);
        const double cell = 2.0 * rmax + std::max(c.skin, 0.0);
        const double span_x = (xmax - xmin) / cell, span_y = (ymax - ymin) / cell;
        // Buckets: a power of two ≥ 2N, at least 16.
        const std::uint64_t buckets = std::bit_ceil(std::max<std::uint64_t>(2 * n, 16));
        const int shift = 64 - std::countr_zero(buckets);
        const bool dense = (span_x + 1.0) * (span_y + 1.0) <= static_cast<double>(buckets);
        const auto nx = dense ? static_cast<std::int64_t>(span_x) + 1 : 0;
        const auto ny = dense ? static_cast<std::int64_t>(span_y) + 1 : 0;
        auto cell_x = [&](std::size_t k) {
            return static_cast<std::int64_t>((p.x[k] - xmin) / cell);
        };
        auto cell_y = [&](std::size_t k) {
            return static_cast<std::int64_t>((p.y[k] - ymin) / cell);
        };
        auto bucket_of = [&](std::int64_t gx, std::int64_t gy) -> std::int32_t {
            if (dense)
                return static_cast<std::int32_t>(gy * nx + gx);
            const std::uint64_t h = (static_cast<std::uint64_t>(gx) * 0x9E3779B97F4A7C15ULL) ^
                                    (static_cast<std::uint64_t>(gy) * 0xC2B2AE3D27D4EB4FULL);
            return static_cast<std::int32_t>((h * 0xFF51AFD7ED558CCDULL) >> shift);
        };
        constexpr std::int64_t no_clamp = std::numeric_limits<std::int64_t>::max();
        const std::size_t table = dense ? static_cast<std::size_t>(nx * ny) : buckets;
        s.bucket.resize(n);
        s.start.assign(table + 1, 0);
        for (std::size_t k = 0; k < n; ++k) {
            s.bucket[k] = bucket_of(std::min(cell_x(k), dense ? nx - 1 : no_clamp),
                                    std::min(cell_y(k), dense ? ny - 1 : no_clamp));
            ++s.start[static_cast<std::size_t>(s.bucket[k]) + 1];
        }
        for (std::size_t t = 1; t <= table; ++t)
            s.start[t] += s.start[t - 1];
        s.sorted.resize(n);
        s.fill.assign(s.start.begin(), s.start.end() - 1);
        for (std::size_t k = 0; k < n; ++k)
            s.sorted[static_cast<std::size_t>(s.fill[static_cast<std::size_t>(s.bucket[k])]++)] =
                static_cast<std::int32_t>(k);
        bonded_partners(b, n, s.bonded_start, s.bonded);

        for (std::size_t a = 0; a < n; ++a) {
            const std::int64_t cx = std::min(cell_x(a), dense ? nx - 1 : no_clamp);
            const std::int64_t cy = std::min(cell_y(a), dense ? ny - 1 : no_clamp);
            std::int32_t seen[9];
            int nseen = 0;
            for (std::int64_t gy = cy - 1; gy <= cy + 1; ++gy)
                for (std::int64_t gx = cx - 1; gx <= cx + 1; ++gx) {
                    if (dense && (gx < 0 || gy < 0 || gx >= nx || gy >= ny))
                        continue;
                    const std::int32_t t = bucket_of(gx, gy);
                    if (!dense && std::find(seen, seen + nseen, t) != seen + nseen)
                        continue;
                    seen[nseen++] = t;
                }
            const auto first_new = s.new_j.size();
            const auto bonded_first = s.bonded.begin() + s.bonded_start[a];
            const auto bonded_last = s.bonded.begin() + s.bonded_start[a + 1];
            for (int q = 0; q < nseen; ++q) {
                const auto t = static_cast<std::size_t>(seen[q]);
                for (auto m = s.start[t]; m < s.start[t + 1]; ++m) {
                    const auto other = s.sorted[static_cast<std::size_t>(m)];
                    if (static_cast<std::size_t>(other) <= a ||
                        !within(p, a, static_cast<std::size_t>(other), c.skin))
                        continue;
                    if (std::find(bonded_first, bonded_last, other) != bonded_last)
                        continue;
                    s.new_j.push_back(other);
                }
            }
            std::sort(s.new_j.begin() + static_cast<std::ptrdiff_t>(first_new), s.new_j.end());
            s.new_i.resize(s.new_j.size(), static_cast<std::int32_t>(a));
        }
    }

    // Carry the history of the pairs present in both lists (both sorted by (i, j)).
    s.new_tangential.assign(s.new_i.size(), 0.0);
    s.new_dashpot_force.assign(s.new_i.size(), 0.0);
    for (std::size_t q = 0, o = 0; q < s.new_i.size() && o < c.i.size();) {
        const auto newer = std::pair{s.new_i[q], s.new_j[q]}, older = std::pair{c.i[o], c.j[o]};
        if (older < newer) {
            ++o;
        } else if (newer < older) {
            ++q;
        } else {
            s.new_tangential[q] = c.tangential[o];
            s.new_dashpot_force[q++] = c.dashpot_force[o++];
        }
    }
    std::swap(c.i, s.new_i);
    std::swap(c.j, s.new_j);
    std::swap(c.tangential, s.new_tangential);
    std::swap(c.dashpot_force, s.new_dashpot_force);
    c.fx.assign(c.i.size(), 0.0);
    c.fy.assign(c.i.size(), 0.0);

    c.ref_x.assign(p.x.begin(), p.x.end());
    c.ref_y.assign(p.y.begin(), p.y.end());
    c.bonds_seen = b.size();
    c.intact_seen = count_intact(b);
    c.valid = true;
    ++c.builds;
}

bool update_contacts(Contacts& c, const Particles& p, const Bonds& b) {
    bool rebuild = !c.valid || c.ref_x.size() != p.size() || c.bonds_seen != b.size() ||
                   c.intact_seen != count_intact(b);
    if (!rebuild) {
        // Largest displacement since the build, as a max reduction over all disks (no early exit:
        // the loop stays branch-free). The compiler does not vectorise std::max (its NaN rule: a
        // NaN never replaces the maximum), so four lanes (core/lanes.hpp) keep a maximum each with
        // that rule; the maximum of a set does not depend on the order it is taken in, so it, hence
        // the decision, is the scalar loop's.
        using lanes::f64x2;
        const std::size_t n = p.size();
        f64x2 worst_a = {0.0, 0.0}, worst_b = {0.0, 0.0};
        auto squared = [&](std::size_t k) {
            const f64x2 dx = lanes::load<f64x2>(&p.x[k]) - lanes::load<f64x2>(&c.ref_x[k]);
            const f64x2 dy = lanes::load<f64x2>(&p.y[k]) - lanes::load<f64x2>(&c.ref_y[k]);
            return dx * dx + dy * dy;
        };
        std::size_t k = 0;
        for (; k + 4 <= n; k += 4) {
            worst_a = lanes::max(worst_a, squared(k));
            worst_b = lanes::max(worst_b, squared(k + 2));
        }
        const f64x2 lane_worst = lanes::max(worst_a, worst_b);
        double worst = std::max(lane_worst[0], lane_worst[1]);
        for (; k < n; ++k) {
            const double dx = p.x[k] - c.ref_x[k], dy = p.y[k] - c.ref_y[k];
            worst = std::max(worst, dx * dx + dy * dy);
        }
        const double half = 0.5 * c.skin;
        rebuild = worst > half * half;
    }
    if (rebuild)
        build_contacts(c, p, b);
    return rebuild;
}

void accumulate_contact_forces(Contacts& c, Particles& p, const ContactLaw& law, double dt) {
    const std::size_t n = c.size();
    const bool friction = law.friction > 0.0 && law.tangential_ratio > 0.0;
    const bool damped = law.damping > 0.0;
    const double kt = law.tangential_ratio * law.normal_stiffness;
    double energy = 0.0, friction_work = 0.0, damping_work = 0.0;
    std::size_t touching = 0;
    for (std::size_t k = 0; k < n; ++k) {
        const auto i = static_cast<std::size_t>(c.i[k]), j = static_cast<std::size_t>(c.j[k]);
        const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
        const double reach = p.radius[i] + p.radius[j];
        const double d2 = dx * dx + dy * dy;
        if (d2 >= reach * reach) {
            // Apart: no force, and the tangential spring is released (its energy dissipated).
            const double s = c.tangential[k];
            friction_work += 0.5 * kt * s * s;
            c.tangential[k] = 0.0;
            c.dashpot_force[k] = 0.0;
            c.fx[k] = 0.0;
            c.fy[k] = 0.0;
            continue;
        }
        ++touching;
        const double d = std::sqrt(d2);
        double nx = 1.0, ny = 0.0; // coincident centres: any direction
        if (d > 0.0)
            nx = dx / d, ny = dy / d;
        const double tx = -ny, ty = nx;
        const double overlap = reach - d;
        const double arm_i = p.radius[i] - 0.5 * overlap, arm_j = p.radius[j] - 0.5 * overlap;
        double vn = 0.0, vt = 0.0, dashpot = 0.0;
        if (friction || damped) {
            const double dvx = p.vx[j] - p.vx[i], dvy = p.vy[j] - p.vy[i];
            vn = dvx * nx + dvy * ny;
            vt = dvx * tx + dvy * ty - p.omega[i] * arm_i - p.omega[j] * arm_j;
            if (damped)
                dashpot = contact_dashpot(law, p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]));
        }
        const ContactResponse r = contact_response(
            overlap, vn, vt, {c.tangential[k], c.dashpot_force[k]}, dashpot, law, dt);
        const double fx = -r.normal * nx + r.tangential * tx;
        const double fy = -r.normal * ny + r.tangential * ty;
        c.fx[k] = fx;
        c.fy[k] = fy;
        p.fx[i] += fx;
        p.fy[i] += fy;
        p.fx[j] -= fx;
        p.fy[j] -= fy;
        p.torque[i] += arm_i * r.tangential;
        p.torque[j] += arm_j * r.tangential;
        energy += r.energy;
        friction_work += r.friction_work;
        damping_work += r.damping_work;
    }
    c.elastic_energy = energy;
    c.touching = touching;
    c.friction_work += friction_work;
    c.damping_work += damping_work;
}

} // namespace cdem
