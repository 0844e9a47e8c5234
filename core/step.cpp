#include "step.hpp"

#include "beam_lanes.hpp"
#include "bond_force.hpp"
#include "lanes.hpp"
#include "parallel.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

// -Wpsabi (core/lanes.hpp): the four-lane templates below return 256-bit vectors, and are only
// inlined into the target("avx2") functions.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

namespace cdem {

void prescribe_boundary_velocities(std::vector<BoundarySet>& sets, Particles& p, double time,
                                   double dt) {
    for (const auto& set : sets) {
        if (!set.held)
            continue;
        const double du =
            motion_fraction(set.motion, time + dt) - motion_fraction(set.motion, time);
        const double vx = set.motion.ux * du / dt, vy = set.motion.uy * du / dt;
        for (auto k : set.members) {
            if (set.held & dof::x)
                p.vx[k] = vx;
            if (set.held & dof::y)
                p.vy[k] = vy;
            if (set.held & dof::rotation)
                p.omega[k] = 0.0;
        }
    }
}

namespace {
// Half kick of disk k's free DOFs: v += ½Δt F/m, ω += ½Δt M/J.
inline void half_kick(Particles& p, std::size_t k, double half_dt) {
    const std::uint8_t held = p.held[k];
    if (!(held & dof::x))
        p.vx[k] += half_dt * p.fx[k] / p.mass[k];
    if (!(held & dof::y))
        p.vy[k] += half_dt * p.fy[k] / p.mass[k];
    if (!(held & dof::rotation))
        p.omega[k] += half_dt * p.torque[k] / p.inertia[k];
}

// The per-disk stages run two or four disks per register (core/lanes.hpp) with the scalar code's
// operations, so they give its bits; held DOFs are selected out rather than branched around.
// Three divisions per disk and half kick make these loops division-bound: lanes share them.
template <class V>
struct Kicked {
    V vx, vy, omega;
};
// half_kick of the disks k … k + width − 1.
template <class V>
inline Kicked<V> half_kick_lanes(const Particles& p, std::size_t k, double half_dt) {
    auto load = [](const double* at) { return lanes::load<V>(at); };
    const std::uint8_t* held = &p.held[k];
    const V vx = load(&p.vx[k]), vy = load(&p.vy[k]), omega = load(&p.omega[k]);
    const V mass = load(&p.mass[k]);
    return {
        lanes::select<V>(lanes::flagged<V>(held, dof::x), vx, vx + half_dt * load(&p.fx[k]) / mass),
        lanes::select<V>(lanes::flagged<V>(held, dof::y), vy, vy + half_dt * load(&p.fy[k]) / mass),
        lanes::select<V>(lanes::flagged<V>(held, dof::rotation), omega,
                         omega + half_dt * load(&p.torque[k]) / load(&p.inertia[k]))};
}

// The per-disk stages work on the disks first … end − 1, so that threads can take ranges of them:
// each disk's values depend on that disk alone, and lanes give the scalar loop's bits, so any
// split gives the same bits.
template <class V>
void kick_and_drift_lanes(Particles& p, double dt, std::size_t first, std::size_t end) {
    constexpr std::size_t w = lanes::width<V>;
    const double h = 0.5 * dt;
    const std::size_t n = end;
    std::size_t k = first;
    for (; k + w <= n; k += w) {
        const Kicked<V> v = half_kick_lanes<V>(p, k, h);
        lanes::store(&p.vx[k], v.vx);
        lanes::store(&p.vy[k], v.vy);
        lanes::store(&p.omega[k], v.omega);
        lanes::store(&p.x[k], lanes::load<V>(&p.x[k]) + dt * v.vx);
        lanes::store(&p.y[k], lanes::load<V>(&p.y[k]) + dt * v.vy);
        lanes::store(&p.phi[k], lanes::load<V>(&p.phi[k]) + dt * v.omega);
    }
    for (; k < n; ++k) {
        half_kick(p, k, h);
        p.x[k] += dt * p.vx[k];
        p.y[k] += dt * p.vy[k];
        p.phi[k] += dt * p.omega[k];
    }
}

template <class V>
void kick_lanes(Particles& p, double dt, std::size_t first, std::size_t end) {
    constexpr std::size_t w = lanes::width<V>;
    const double h = 0.5 * dt;
    const std::size_t n = end;
    std::size_t k = first;
    for (; k + w <= n; k += w) {
        const Kicked<V> v = half_kick_lanes<V>(p, k, h);
        lanes::store(&p.vx[k], v.vx);
        lanes::store(&p.vy[k], v.vy);
        lanes::store(&p.omega[k], v.omega);
    }
    for (; k < n; ++k)
        half_kick(p, k, h);
}

// The loop over beams: blocks of bonds evaluated by beam_block (core/beam_lanes.hpp), then added in
// bond order, so that every disk sums the same terms in the same order as a loop over
// bond_response would.
// Whether bond k adds a force in the beam loop: intact, and not left to the interface loop.
inline bool carries_force(const Bonds& b, std::size_t k, bool skip_interface) {
    return b.state[k] == BondState::intact &&
           !(skip_interface && b.family[k] == BondFamily::interface);
}

template <class V>
void beam_forces_lanes(const Bonds& b, Particles& p, bool skip_interface) {
    const std::size_t n = b.size();
    auto carries = [&](std::size_t k) { return carries_force(b, k, skip_interface); };
    auto add = [&](std::size_t k, double fx, double fy, double torque_i, double torque_j) {
        const std::int32_t i = b.i[k], j = b.j[k];
        p.fx[i] += fx;
        p.fy[i] += fy;
        p.fx[j] -= fx;
        p.fy[j] -= fy;
        p.torque[i] += torque_i;
        p.torque[j] += torque_j;
    };
    constexpr std::size_t w = BeamBlockOf<V>::size;
    BeamBlockOf<V> r;
    std::size_t k = 0;
    for (; k + w <= n; k += w) {
        // Every block is evaluated: testing first whether any of its bonds carries force costs
        // more (a branch per bond) than the lanes of the few broken ones.
        beam_block<false>(b, p, k, r);
        for (std::size_t q = 0; q < w; ++q)
            if (carries(k + q))
                add(k + q, r.fx[q], r.fy[q], r.torque_i[q], r.torque_j[q]);
    }
    for (; k < n; ++k) {
        if (!carries(k))
            continue;
        const BeamResponse rk = bond_response(b, p, k);
        add(k, rk.fx, rk.fy, rk.torque_i, rk.torque_j);
    }
}

// The first pass of the threaded loop (core/force_gather.hpp): the responses of bonds
// first … end − 1 into the per-bond arrays. `first` is a multiple of the block size, so the
// blocks are those of beam_forces_lanes and the values its bits.
template <class V>
void bond_responses_lanes(const Bonds& b, const Particles& p, bool skip_interface,
                          std::size_t first, std::size_t end, BeamForceGather& g) {
    constexpr std::size_t w = BeamBlockOf<V>::size;
    BeamBlockOf<V> r;
    std::size_t k = first;
    for (; k + w <= end; k += w) {
        beam_block<false>(b, p, k, r);
        for (std::size_t q = 0; q < w; ++q) {
            g.response[k + q] = {r.fx[q], r.fy[q], r.torque_i[q], r.torque_j[q]};
            g.carries[k + q] = carries_force(b, k + q, skip_interface);
        }
    }
    for (; k < end; ++k) {
        g.carries[k] = carries_force(b, k, skip_interface);
        if (!g.carries[k])
            continue;
        const BeamResponse rk = bond_response(b, p, k);
        g.response[k] = {rk.fx, rk.fy, rk.torque_i, rk.torque_j};
    }
}

// The second pass: disks first … end − 1 add the responses of their bonds in ascending bond id,
// with the operations beam_forces_lanes's `add` applies to them (+= on disk i, −= on disk j for
// the force; each end's own torque), starting from the forces they already hold.
void gather_bond_responses(const BeamForceGather& g, Particles& p, std::size_t first,
                           std::size_t end) {
    for (std::size_t d = first; d < end; ++d) {
        double fx = p.fx[d], fy = p.fy[d], torque = p.torque[d];
        const auto from = static_cast<std::size_t>(g.first[d]),
                   to = static_cast<std::size_t>(g.first[d + 1]);
        for (std::size_t e = from; e < to; ++e) {
            const std::size_t k = g.incidence[e] >> 1;
            if (!g.carries[k])
                continue;
            const BeamForceGather::Response& r = g.response[k];
            if (g.incidence[e] & 1u) {
                fx -= r.fx;
                fy -= r.fy;
                torque += r.torque_j;
            } else {
                fx += r.fx;
                fy += r.fy;
                torque += r.torque_i;
            }
        }
        p.fx[d] = fx;
        p.fy[d] = fy;
        p.torque[d] = torque;
    }
}

// The incidence rows of the bonds on the disks, by a counting sort over the bonds in id order
// (so each row comes out in ascending bond id), and room for the responses.
void build_gather(const Bonds& b, std::size_t disks, BeamForceGather& g) {
    const std::size_t n = b.size();
    if (n > (std::size_t{1} << 31) - 1)
        throw std::length_error("threaded beam loop: more than 2^31 - 1 bonds");
    g.first.assign(disks + 1, 0);
    for (std::size_t k = 0; k < n; ++k) {
        ++g.first[static_cast<std::size_t>(b.i[k]) + 1];
        ++g.first[static_cast<std::size_t>(b.j[k]) + 1];
    }
    for (std::size_t d = 0; d < disks; ++d)
        g.first[d + 1] += g.first[d];
    g.incidence.resize(2 * n);
    std::vector<std::int64_t> fill(g.first.begin(), g.first.end() - 1);
    for (std::size_t k = 0; k < n; ++k) {
        const auto code = static_cast<std::uint32_t>(2 * k);
        g.incidence[static_cast<std::size_t>(fill[static_cast<std::size_t>(b.i[k])]++)] = code;
        g.incidence[static_cast<std::size_t>(fill[static_cast<std::size_t>(b.j[k])]++)] = code + 1u;
    }
    g.response.resize(n);
    g.carries.resize(n);
    g.built_for_bonds = n;
    g.built_for_disks = disks;
}

// Σ (1 − D) U over intact bonds, in bond order, as a scalar loop sums it.
template <class V>
double strain_energy_lanes(const Bonds& b, const Particles& p) {
    const std::size_t n = b.size();
    constexpr std::size_t w = BeamBlockOf<V>::size;
    BeamBlockOf<V> r;
    double e = 0.0;
    std::size_t k = 0;
    for (; k + w <= n; k += w) {
        beam_block<true>(b, p, k, r);
        for (std::size_t q = 0; q < w; ++q)
            if (b.state[k + q] == BondState::intact)
                e += (1.0 - b.damage[k + q]) * r.energy[q];
    }
    for (; k < n; ++k)
        if (b.state[k] == BondState::intact)
            e += (1.0 - b.damage[k]) * bond_response(b, p, k).energy;
    return e;
}

// Cundall's local damping: a force opposed to the velocity with magnitude α |F|. It removes
// energy in proportion to the unbalanced force, so a body in steady motion is not slowed.
// Written without branches: the sign of a velocity is random from disk to disk, and a branch on it
// mispredicts about once per disk (it cost 14 % of a step).
inline double local_damping_force(double force, double velocity, double alpha) {
    const double sign = static_cast<double>((velocity > 0.0) - (velocity < 0.0));
    return -alpha * std::abs(force) * sign;
}
// 1 for a free DOF, 0 for a held one.
inline double free_dof(std::uint8_t held, std::uint8_t bit) {
    return (held & bit) ? 0.0 : 1.0;
}
// The damping force of one DOF: free · (local − c m v).
inline double damping_force(double force, double velocity, double mass, const Damping& d,
                            std::uint8_t held, std::uint8_t bit) {
    return free_dof(held, bit) *
           (local_damping_force(force, velocity, d.local) - d.viscous * mass * velocity);
}
// The same for the lanes: sign(v) ∈ {−1, 0, 1} and the 0/1 factor of free DOFs by selection, the
// rest as above.
template <class V>
inline V damping_force_lanes(V force, V velocity, V mass, const Damping& d,
                             lanes::mask_of<V> held) {
    const V one = V{} + 1.0, zero = V{};
    const V sign =
        lanes::select<V>(velocity > 0.0, one, lanes::select<V>(velocity < 0.0, -one, zero));
    const V local = -d.local * lanes::abs(force) * sign;
    return lanes::select<V>(held, zero, one) * (local - d.viscous * mass * velocity);
}

// The damping of disks first … end − 1, and the power it takes out of them, summed in disk order.
template <class V>
double damping_lanes(Particles& p, const Damping& d, std::size_t first, std::size_t end) {
    constexpr std::size_t w = lanes::width<V>;
    auto load = [](const double* at) { return lanes::load<V>(at); };
    const std::size_t n = end;
    double power = 0.0;
    std::size_t k = first;
    for (; k + w <= n; k += w) {
        const std::uint8_t* held = &p.held[k];
        const V vx = load(&p.vx[k]), vy = load(&p.vy[k]), omega = load(&p.omega[k]);
        const V mass = load(&p.mass[k]);
        const V fx =
            damping_force_lanes<V>(load(&p.fx[k]), vx, mass, d, lanes::flagged<V>(held, dof::x));
        const V fy =
            damping_force_lanes<V>(load(&p.fy[k]), vy, mass, d, lanes::flagged<V>(held, dof::y));
        const V mz = damping_force_lanes<V>(load(&p.torque[k]), omega, load(&p.inertia[k]), d,
                                            lanes::flagged<V>(held, dof::rotation));
        lanes::store(&p.fx[k], load(&p.fx[k]) + fx);
        lanes::store(&p.fy[k], load(&p.fy[k]) + fy);
        lanes::store(&p.torque[k], load(&p.torque[k]) + mz);
        // the power in disk order, as the scalar loop sums it
        const V work = fx * vx + fy * vy + mz * omega;
        for (std::size_t q = 0; q < w; ++q)
            power -= work[q];
    }
    for (; k < n; ++k) {
        const std::uint8_t held = p.held[k];
        const double fx = damping_force(p.fx[k], p.vx[k], p.mass[k], d, held, dof::x);
        const double fy = damping_force(p.fy[k], p.vy[k], p.mass[k], d, held, dof::y);
        const double mz =
            damping_force(p.torque[k], p.omega[k], p.inertia[k], d, held, dof::rotation);
        p.fx[k] += fx;
        p.fy[k] += fy;
        p.torque[k] += mz;
        power -= fx * p.vx[k] + fy * p.vy[k] + mz * p.omega[k];
    }
    return power;
}

#if defined(CDEM_LANES_AVX2)
// The four-lane instances, compiled for AVX2 (without FMA: -ffp-contract=off and no "fma" target)
// and flattened so that the lane helpers are compiled with them; used where the CPU has AVX2.
[[gnu::target("avx2"), gnu::flatten]] void kick_and_drift_avx2(Particles& p, double dt,
                                                               std::size_t first, std::size_t end) {
    kick_and_drift_lanes<lanes::f64x4>(p, dt, first, end);
}
[[gnu::target("avx2"), gnu::flatten]] void kick_avx2(Particles& p, double dt, std::size_t first,
                                                     std::size_t end) {
    kick_lanes<lanes::f64x4>(p, dt, first, end);
}
[[gnu::target("avx2"), gnu::flatten]] void beam_forces_avx2(const Bonds& b, Particles& p,
                                                            bool skip_interface) {
    beam_forces_lanes<lanes::f64x4>(b, p, skip_interface);
}
[[gnu::target("avx2"), gnu::flatten]] void bond_responses_avx2(const Bonds& b, const Particles& p,
                                                               bool skip_interface,
                                                               std::size_t first, std::size_t end,
                                                               BeamForceGather& g) {
    bond_responses_lanes<lanes::f64x4>(b, p, skip_interface, first, end, g);
}
[[gnu::target("avx2"), gnu::flatten]] double strain_energy_avx2(const Bonds& b,
                                                                const Particles& p) {
    return strain_energy_lanes<lanes::f64x4>(b, p);
}
[[gnu::target("avx2"), gnu::flatten]] double damping_avx2(Particles& p, const Damping& d,
                                                          std::size_t first, std::size_t end) {
    return damping_lanes<lanes::f64x4>(p, d, first, end);
}

bool four_lanes() {
    return lanes::width_in_use() == 4;
}
#endif

// The width-dispatched range functions the threads call. The OpenMP regions below are in plain
// functions: a region inside a target("avx2") function would be outlined without that target,
// and its lane helpers compiled for two lanes.
void kick_and_drift_range(Particles& p, double dt, std::size_t first, std::size_t end) {
#if defined(CDEM_LANES_AVX2)
    if (four_lanes())
        return kick_and_drift_avx2(p, dt, first, end);
#endif
    kick_and_drift_lanes<lanes::f64x2>(p, dt, first, end);
}
void kick_range(Particles& p, double dt, std::size_t first, std::size_t end) {
#if defined(CDEM_LANES_AVX2)
    if (four_lanes())
        return kick_avx2(p, dt, first, end);
#endif
    kick_lanes<lanes::f64x2>(p, dt, first, end);
}
double damping_range(Particles& p, const Damping& d, std::size_t first, std::size_t end) {
#if defined(CDEM_LANES_AVX2)
    if (four_lanes())
        return damping_avx2(p, d, first, end);
#endif
    return damping_lanes<lanes::f64x2>(p, d, first, end);
}
void bond_responses_range(const Bonds& b, const Particles& p, bool skip_interface,
                          std::size_t first, std::size_t end, BeamForceGather& g) {
#if defined(CDEM_LANES_AVX2)
    if (four_lanes())
        return bond_responses_avx2(b, p, skip_interface, first, end, g);
#endif
    bond_responses_lanes<lanes::f64x2>(b, p, skip_interface, first, end, g);
}

// Thread `t` of `count`'s share of n items: a contiguous range whose first item is a multiple of
// `align` (the lane or block width), so that every range's lanes are the one-thread loop's.
struct Range {
    std::size_t first, end;
};
Range share(std::size_t n, int t, int count, std::size_t align) {
    const std::size_t per =
        (n + static_cast<std::size_t>(count) - 1) / static_cast<std::size_t>(count);
    const std::size_t chunk = (per + align - 1) / align * align;
    const std::size_t first = std::min(n, static_cast<std::size_t>(t) * chunk);
    return {first, std::min(n, first + chunk)};
}

// Below this many items per thread a stage runs on one: the fork and join would cost more.
constexpr std::size_t min_items_per_thread = 2048;

int threads_for(std::size_t n) {
    const int wanted = parallel::threads();
    if (wanted <= 1)
        return 1;
    const auto useful = static_cast<int>(std::max<std::size_t>(1, n / min_items_per_thread));
    return std::min(wanted, useful);
}

// f(first, end) over the disks, split over the threads.
template <class F>
void over_disk_ranges(std::size_t n, F&& f) {
    const int count = threads_for(n);
    if (count == 1)
        return f(std::size_t{0}, n);
#pragma omp parallel num_threads(count)
    {
        const Range r = share(n, omp_get_thread_num(), omp_get_num_threads(), 8);
        f(r.first, r.end);
    }
}

// The damping power is summed over fixed chunks of disks, each in disk order, then over the
// chunks in order: a sum whose order is the same at any thread count.
constexpr std::size_t power_chunk = 4096;

} // namespace

void kick_and_drift(Particles& p, double dt) {
    over_disk_ranges(p.size(), [&](std::size_t first, std::size_t end) {
        kick_and_drift_range(p, dt, first, end);
    });
}

void kick_drift_and_clear(Particles& p, double dt) {
    over_disk_ranges(p.size(), [&](std::size_t first, std::size_t end) {
        kick_and_drift_range(p, dt, first, end);
        std::fill(p.fx.begin() + static_cast<std::ptrdiff_t>(first),
                  p.fx.begin() + static_cast<std::ptrdiff_t>(end), 0.0);
        std::fill(p.fy.begin() + static_cast<std::ptrdiff_t>(first),
                  p.fy.begin() + static_cast<std::ptrdiff_t>(end), 0.0);
        std::fill(p.torque.begin() + static_cast<std::ptrdiff_t>(first),
                  p.torque.begin() + static_cast<std::ptrdiff_t>(end), 0.0);
    });
}

void clear_forces(Particles& p) {
    std::fill(p.fx.begin(), p.fx.end(), 0.0);
    std::fill(p.fy.begin(), p.fy.end(), 0.0);
    std::fill(p.torque.begin(), p.torque.end(), 0.0);
}

void accumulate_beam_forces(const Bonds& b, Particles& p, bool skip_interface) {
#if defined(CDEM_LANES_AVX2)
    if (four_lanes())
        return beam_forces_avx2(b, p, skip_interface);
#endif
    beam_forces_lanes<lanes::f64x2>(b, p, skip_interface);
}

void accumulate_beam_forces(const Bonds& b, Particles& p, bool skip_interface,
                            BeamForceGather& gather) {
    const int count = threads_for(b.size());
    if (count == 1)
        return accumulate_beam_forces(b, p, skip_interface);
    if (gather.built_for_bonds != b.size() || gather.built_for_disks != p.size())
        build_gather(b, p.size(), gather);
    const std::size_t n = b.size(), disks = p.size();
#pragma omp parallel num_threads(count)
    {
        const int t = omp_get_thread_num(), of = omp_get_num_threads();
        const Range bonds = share(n, t, of, BeamBlockOf<lanes::f64x4>::size);
        bond_responses_range(b, p, skip_interface, bonds.first, bonds.end, gather);
#pragma omp barrier
        const Range own = share(disks, t, of, 1);
        gather_bond_responses(gather, p, own.first, own.end);
    }
}

void apply_point_loads(const std::vector<PointLoad>& loads, Particles& p) {
    for (const auto& l : loads) {
        p.fx[l.particle] += l.fx;
        p.fy[l.particle] += l.fy;
        p.torque[l.particle] += l.torque;
    }
}

void measure_reactions(std::vector<BoundarySet>& sets, const Particles& p) {
    for (auto& set : sets) {
        double fx = 0.0, fy = 0.0, t = 0.0;
        for (auto k : set.members) {
            fx += p.fx[k];
            fy += p.fy[k];
            t += p.torque[k];
        }
        set.reaction_x = -fx;
        set.reaction_y = -fy;
        set.reaction_torque = -t;
    }
}

namespace {
// The damping power of disks first … end − 1 of one chunk (and whatever else the chunk's pass
// does), over the fixed chunks of power_chunk disks on the threads, then summed over the chunks
// in order: the one order of the sum at every thread count.
template <class PowerOfChunk>
double summed_over_power_chunks(std::size_t n, PowerOfChunk&& power_of) {
    const std::size_t chunks = (n + power_chunk - 1) / power_chunk;
    // One buffer per calling thread (studies step several models at once); the workers reach
    // the caller's through this reference, since a thread_local name means each thread's own.
    thread_local std::vector<double> buffer;
    std::vector<double>& partial = buffer;
    partial.assign(chunks, 0.0);
    auto chunk = [&](std::size_t c) {
        const std::size_t first = c * power_chunk;
        partial[c] = power_of(first, std::min(n, first + power_chunk));
    };
    const int count = threads_for(n);
    if (count == 1) {
        for (std::size_t c = 0; c < chunks; ++c)
            chunk(c);
    } else {
        const auto signed_chunks = static_cast<std::int64_t>(chunks);
#pragma omp parallel for num_threads(count) schedule(static)
        for (std::int64_t c = 0; c < signed_chunks; ++c)
            chunk(static_cast<std::size_t>(c));
    }
    double power = 0.0;
    for (double part : partial)
        power += part;
    return power;
}
} // namespace

double apply_damping(Particles& p, const Damping& d) {
    if (d.local == 0.0 && d.viscous == 0.0)
        return 0.0;
    return summed_over_power_chunks(p.size(), [&](std::size_t first, std::size_t end) {
        return damping_range(p, d, first, end);
    });
}

double damp_and_kick(Particles& p, const Damping& d, double dt) {
    if (d.local == 0.0 && d.viscous == 0.0) {
        kick(p, dt);
        return 0.0;
    }
    return summed_over_power_chunks(p.size(), [&](std::size_t first, std::size_t end) {
        const double power = damping_range(p, d, first, end);
        kick_range(p, dt, first, end);
        return power;
    });
}

void kick(Particles& p, double dt) {
    over_disk_ranges(p.size(),
                     [&](std::size_t first, std::size_t end) { kick_range(p, dt, first, end); });
}

void compute_initial_forces(Model& m) {
    if (m.contact.enabled) {
        move_tools(m.contact.tools, m.time, 0.0);
        update_contacts(m.contact.list, m.particles, m.bonds);
    }
    clear_forces(m.particles);
    accumulate_beam_forces(m.bonds, m.particles, m.interface.enabled, m.beam_gather);
    if (m.interface.enabled)
        accumulate_interface_forces(m.bonds, m.particles, m.interface.law, interface_members(m),
                                    m.step, m.interface.events);
    // dt = 0: no tangential spring or dashpot history advances
    if (m.contact.enabled) {
        accumulate_contact_forces(m.contact.list, m.particles, m.contact.law, 0.0);
        accumulate_tool_forces(m.contact.tools, m.particles, m.contact.law, 0.0);
    }
    apply_point_loads(m.loads, m.particles);
    measure_reactions(m.boundaries, m.particles);
}

double stable_time_step(const Particles& p, const Bonds& b, double safety) {
    double bound = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < b.size(); ++k) {
        if (b.state[k] != BondState::intact)
            continue;
        const std::int32_t i = b.i[k], j = b.j[k];
        const double k_axial = b.axial_stiffness[k];            // E S/L0
        const double k_rotation = 2.0 * b.bending_stiffness[k]; // 4 E I/L0
        const double m = std::min(p.mass[i], p.mass[j]);
        const double J = std::min(p.inertia[i], p.inertia[j]);
        bound = std::min({bound, std::sqrt(m / k_axial), std::sqrt(J / k_rotation)});
    }
    return safety * bound;
}

double kinetic_energy(const Particles& p) {
    double e = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k)
        e += 0.5 * (p.mass[k] * (p.vx[k] * p.vx[k] + p.vy[k] * p.vy[k]) +
                    p.inertia[k] * p.omega[k] * p.omega[k]);
    return e;
}

double beam_strain_energy(const Bonds& b, const Particles& p) {
    // (1 − D): damaged interface bonds, MODEL.md §7
#if defined(CDEM_LANES_AVX2)
    if (four_lanes())
        return strain_energy_avx2(b, p);
#endif
    return strain_energy_lanes<lanes::f64x2>(b, p);
}

} // namespace cdem
