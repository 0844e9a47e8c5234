#include "packing.hpp"

#include "lanes.hpp"
#include "seeds.hpp"

#include <boost/math/distributions/normal.hpp>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <boost/random/uniform_real_distribution.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

// -Wpsabi: see core/lanes.hpp. For the whole file: GCC reports the lane helpers' instances at
// the end of the translation unit.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

namespace cdem {

namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();

// What an event is about: a disk id ≥ 0, or one of these.
enum Partner : std::int32_t {
    wall_left = -1,
    wall_right = -2,
    wall_bottom = -3,
    wall_top = -4,
    cell_crossing = -5,
};

struct Event {
    double time;
    std::int32_t disk;
    std::int32_t partner;        // Partner or disk id
    std::int32_t target_cell;    // for cell crossings
    std::uint32_t count_partner; // the partner's collision counter at prediction: if it has
                                 // changed since, the partner changed course (MODEL.md §2,
                                 // step 6) and the event is stale
};

// Earliest first; ties broken by ids so the order never depends on the heap's internals.
struct Later {
    bool operator()(const Event& a, const Event& b) const {
        if (a.time != b.time)
            return a.time > b.time;
        if (a.disk != b.disk)
            return a.disk > b.disk;
        return a.partner > b.partner;
    }
};

// One pending event per disk, in a 4-ary heap indexed by disk (MODEL.md §2, step 6): a new
// prediction replaces the disk's event where it stands and moves it up or down. Every event in
// the heap is therefore current for its disk (a collision re-predicts both parties, a rescaling
// all disks), none is ever popped stale, and the heap holds exactly one entry per disk — a third
// of the entries and half of the pops of a heap that lets superseded events sink out. Four
// children per node: half the levels of a binary heap, the four in one or two cache lines. Any
// heap pops the same sequence: Later is a total order on the disks' events.
class EventQueue {
  public:
    explicit EventQueue(std::size_t disks) : where_(disks, -1) { heap_.reserve(disks); }

    [[nodiscard]] bool empty() const { return heap_.empty(); }
    [[nodiscard]] const Event& top() const { return heap_.front(); }

    // e becomes its disk's pending event.
    void set(const Event& e) {
        std::int32_t& at = where_[static_cast<std::size_t>(e.disk)];
        if (at < 0) {
            at = static_cast<std::int32_t>(heap_.size());
            heap_.push_back(e);
            sift_up(static_cast<std::size_t>(at));
            return;
        }
        const auto k = static_cast<std::size_t>(at);
        const bool earlier = Later{}(heap_[k], e);
        heap_[k] = e;
        if (earlier)
            sift_up(k);
        else
            sift_down(k);
    }

    void clear() {
        for (const Event& e : heap_)
            where_[static_cast<std::size_t>(e.disk)] = -1;
        heap_.clear();
    }

  private:
    void place(std::size_t k, const Event& e) {
        heap_[k] = e;
        where_[static_cast<std::size_t>(e.disk)] = static_cast<std::int32_t>(k);
    }
    static constexpr std::size_t arity = 4;
    void sift_up(std::size_t k) {
        const Event e = heap_[k];
        while (k > 0) {
            const std::size_t parent = (k - 1) / arity;
            if (!Later{}(heap_[parent], e))
                break;
            place(k, heap_[parent]);
            k = parent;
        }
        place(k, e);
    }
    void sift_down(std::size_t k) {
        const Event e = heap_[k];
        const std::size_t n = heap_.size();
        for (;;) {
            const std::size_t first = arity * k + 1;
            if (first >= n)
                break;
            std::size_t child = first; // the earliest of the children
            for (std::size_t c = first + 1; c < std::min(first + arity, n); ++c)
                if (Later{}(heap_[child], heap_[c]))
                    child = c;
            if (!Later{}(e, heap_[child]))
                break;
            place(k, heap_[child]);
            k = child;
        }
        place(k, e);
    }

    std::vector<Event> heap_;
    std::vector<std::int32_t> where_; // each disk's index in heap_, −1 before its first event
};

// The hot state of one disk, together: the event loop reaches disks in random order, one
// neighbour after another, and one cache line per neighbour is what it can afford (an array per
// field cost six).
struct Disk {
    double x, y, vx, vy;
    double t; // time of the last update: the disk is at (x, y) + v (t' − t) at time t'
    double r; // target radius R*
    [[nodiscard]] double mass() const { return r * r; }
};

// A disk's neighbours as the collision-time lanes read them, one array per quantity, with
// room for the padding to whole four-lane registers.
struct PairCandidates : PairLanes {
    std::vector<std::int32_t> ids;
    std::vector<double> storage;
    std::int32_t* id = nullptr;
    void resize(std::size_t n) {
        const std::size_t stride = (n + 3) / 4 * 4;
        ids.assign(stride, -1);
        storage.assign(6 * stride, 0.0);
        id = ids.data();
        double* const base = storage.data();
        rx = base, ry = base + stride, wx = base + 2 * stride, wy = base + 3 * stride;
        radius_sum = base + 4 * stride, tau = base + 5 * stride;
    }
};

// The hard-disk system in reduced units: lengths in R̄, unit thermal energy, masses ∝ R*².
class System {
  public:
    System(const std::vector<double>& radii, double width, double height, double s0, double growth)
        : width_(width), height_(height), s0_(s0), growth_(growth) {
        const std::size_t n = radii.size();
        const double r_max = *std::max_element(radii.begin(), radii.end());
        // Two disks that can touch before s = 1 are within 2 R*_max: cells at least that wide
        // make the 3 × 3 neighbourhood complete.
        nx_ = std::max<std::int32_t>(1, static_cast<std::int32_t>(width_ / (2.0 * r_max)));
        ny_ = std::max<std::int32_t>(1, static_cast<std::int32_t>(height_ / (2.0 * r_max)));
        cw_ = width_ / nx_;
        ch_ = height_ / ny_;
        const auto cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
        in_cell_.assign(cells, 0);
        members_.assign(cells * slots(), -1);
        candidates_.resize(9 * slots());
        d_.resize(n);
        for (std::size_t i = 0; i < n; ++i)
            d_[i] = {0.0, 0.0, 0.0, 0.0, 0.0, radii[i]};
        count_.assign(n, 0);
        cell_.assign(n, -1);
        slot_.assign(n, -1);
    }

    [[nodiscard]] std::size_t size() const { return d_.size(); }
    [[nodiscard]] double scale(double t) const { return s0_ + growth_ * t; }
    [[nodiscard]] const Disk& disk(std::size_t i) const { return d_[i]; }
    [[nodiscard]] std::uint32_t count(std::int32_t i) const { return count_[i]; }

    // Random sequential addition at scale s0: each disk is drawn uniformly in the box until it
    // overlaps no disk placed before it.
    template <class Engine>
    void place(Engine& engine) {
        for (std::int32_t i = 0; i < static_cast<std::int32_t>(size()); ++i) {
            Disk& di = d_[i];
            const double ri = s0_ * di.r;
            // An empty range would make Boost's uniform_real_distribution loop forever.
            if (!(width_ > 2.0 * ri && height_ > 2.0 * ri))
                throw std::invalid_argument(
                    "packing: the box (" + std::to_string(width_) + " x " +
                    std::to_string(height_) +
                    " mean radii) is narrower than a disk; raise packing.disks or bring "
                    "packing.aspect_ratio closer to 1");
            boost::random::uniform_real_distribution<double> ux(ri, width_ - ri),
                uy(ri, height_ - ri);
            constexpr int max_attempts = 100000;
            int attempt = 0;
            for (; attempt < max_attempts; ++attempt) {
                di.x = ux(engine);
                di.y = uy(engine);
                if (!overlaps_placed(i))
                    break;
            }
            if (attempt == max_attempts)
                throw std::runtime_error("packing: cannot place disk " + std::to_string(i) +
                                         " at the initial scale; the box is too small");
            insert(i, cell_of(di.x, di.y));
        }
    }

    // Places disks at given positions and velocities (all at time 0).
    void set_state(const HardDisks& h) {
        for (std::int32_t i = 0; i < static_cast<std::int32_t>(size()); ++i) {
            d_[i].x = h.x[i];
            d_[i].y = h.y[i];
            d_[i].vx = h.vx[i];
            d_[i].vy = h.vy[i];
            insert(i, cell_of(d_[i].x, d_[i].y));
        }
    }

    // Maxwell–Boltzmann velocities at kT = 1 (½ m v² = ½ per degree of freedom).
    template <class Engine>
    void draw_velocities(Engine& engine) {
        boost::random::normal_distribution<double> normal(0.0, 1.0);
        for (auto& di : d_) {
            const double v = 1.0 / std::sqrt(di.mass());
            di.vx = v * normal(engine);
            di.vy = v * normal(engine);
        }
        rescale_velocities(0.0);
    }

    // Sets the mean kinetic energy per disk to kT = 1 (two degrees of freedom). Every trajectory
    // changes, so every pending event becomes stale.
    void rescale_velocities(double t) {
        double energy = 0.0;
        for (std::size_t i = 0; i < size(); ++i) {
            advance(static_cast<std::int32_t>(i), t);
            energy += 0.5 * d_[i].mass() * (d_[i].vx * d_[i].vx + d_[i].vy * d_[i].vy);
        }
        const double factor = std::sqrt(static_cast<double>(size()) / energy);
        for (std::size_t i = 0; i < size(); ++i) {
            d_[i].vx *= factor;
            d_[i].vy *= factor;
            ++count_[i];
        }
    }

    void advance(std::int32_t i, double t) {
        Disk& di = d_[i];
        const double dt = t - di.t;
        di.x += di.vx * dt;
        di.y += di.vy * dt;
        di.t = t;
    }

    // Disk i's next event from time t (i must be advanced to t): the earliest of its cell
    // crossing, its wall collisions and its collisions with the disks of the 3 × 3 cells.
    // e.time holds the delay while candidates are compared, the absolute time on return.
    [[nodiscard]] Event predict(std::int32_t i, double t) const {
        const Disk& di = d_[i];
        Event e{infinity, i, cell_crossing, cell_[i], 0};
        const std::int32_t c = cell_[i], cx = c % nx_, cy = c / nx_;
        // cell crossing
        if (di.vx > 0.0 && cx + 1 < nx_)
            consider(e, ((cx + 1) * cw_ - di.x) / di.vx, cell_crossing, c + 1);
        if (di.vx < 0.0 && cx > 0)
            consider(e, (cx * cw_ - di.x) / di.vx, cell_crossing, c - 1);
        if (di.vy > 0.0 && cy + 1 < ny_)
            consider(e, ((cy + 1) * ch_ - di.y) / di.vy, cell_crossing, c + nx_);
        if (di.vy < 0.0 && cy > 0)
            consider(e, (cy * ch_ - di.y) / di.vy, cell_crossing, c - nx_);
        // walls: the rim approaches a wall at the disk's speed plus its growth speed
        const double s = scale(t), ri = s * di.r, gi = growth_ * di.r;
        if (gi - di.vx > 0.0)
            consider(e, (di.x - ri) / (gi - di.vx), wall_left, -1);
        if (gi + di.vx > 0.0)
            consider(e, (width_ - di.x - ri) / (gi + di.vx), wall_right, -1);
        if (gi - di.vy > 0.0)
            consider(e, (di.y - ri) / (gi - di.vy), wall_bottom, -1);
        if (gi + di.vy > 0.0)
            consider(e, (height_ - di.y - ri) / (gi + di.vy), wall_top, -1);
        // disks: the neighbours' relative positions and velocities first, their collision times
        // on lanes, then the earliest. The earliest is the smallest (τ, k) after the walls and
        // cell edges (a disk ties with them and loses), whatever order the cells list disks in.
        PairCandidates& near = candidates_;
        std::size_t n = 0;
        for (std::int32_t gy = std::max(cy - 1, 0); gy <= std::min(cy + 1, ny_ - 1); ++gy)
            for (std::int32_t gx = std::max(cx - 1, 0); gx <= std::min(cx + 1, nx_ - 1); ++gx) {
                const auto cell = static_cast<std::size_t>(gy * nx_ + gx);
                const std::int32_t* members = &members_[cell * slots()];
                for (std::int32_t m = 0; m < in_cell_[cell]; ++m) {
                    const std::int32_t k = members[m];
                    const Disk& dk = d_[k];
                    const double lag = t - dk.t;
                    near.id[n] = k;
                    near.rx[n] = dk.x + dk.vx * lag - di.x;
                    near.ry[n] = dk.y + dk.vy * lag - di.y;
                    near.wx[n] = dk.vx - di.vx;
                    near.wy[n] = dk.vy - di.vy;
                    near.radius_sum[n] = di.r + dk.r;
                    n += k != i; // i itself is written and overwritten
                }
            }
        neighbour_collision_times(near, s, growth_, n);
        for (std::size_t q = 0; q < n; ++q) {
            const double tau = near.tau[q];
            const std::int32_t k = near.id[q];
            if (tau < e.time || (tau == e.time && e.partner >= 0 && k < e.partner))
                e.time = tau, e.partner = k, e.target_cell = -1;
        }
        if (e.partner >= 0)
            e.count_partner = count_[e.partner];
        e.time += t;
        return e;
    }

    // MODEL.md §2, step 5: elastic exchange of normal momentum in the frame of the growing rims,
    // so that the pair separates as fast as it approached, relative to the growth speed g.
    void collide(std::int32_t i, std::int32_t j, double t) {
        advance(i, t);
        advance(j, t);
        Disk &di = d_[i], &dj = d_[j];
        const double rx = dj.x - di.x, ry = dj.y - di.y;
        const double d = std::sqrt(rx * rx + ry * ry);
        const double nx = rx / d, ny = ry / d;
        const double u = (dj.vx - di.vx) * nx + (dj.vy - di.vy) * ny;
        const double g = growth_ * (di.r + dj.r);
        if (u < g) {
            const double du = 2.0 * (g - u), total = di.mass() + dj.mass();
            const double share_i = dj.mass() / total * du, share_j = di.mass() / total * du;
            di.vx -= share_i * nx;
            di.vy -= share_i * ny;
            dj.vx += share_j * nx;
            dj.vy += share_j * ny;
        }
        ++count_[i];
        ++count_[j];
    }

    // A wall reflects the rim's approach speed, in the frame where the rim grows.
    void bounce(std::int32_t i, std::int32_t wall, double t) {
        advance(i, t);
        Disk& di = d_[i];
        const double gi = growth_ * di.r;
        switch (wall) {
        case wall_left:
            di.vx = 2.0 * gi - di.vx;
            break;
        case wall_right:
            di.vx = -2.0 * gi - di.vx;
            break;
        case wall_bottom:
            di.vy = 2.0 * gi - di.vy;
            break;
        default:
            di.vy = -2.0 * gi - di.vy;
            break;
        }
        ++count_[i];
    }

    void cross(std::int32_t i, std::int32_t target, double t) {
        advance(i, t);
        remove(i);
        insert(i, target);
    }

  private:
    static void consider(Event& e, double tau, std::int32_t partner, std::int32_t target) {
        tau = std::max(tau, 0.0); // a rim a rounding error past a wall or cell edge: now
        if (tau < e.time)
            e.time = tau, e.partner = partner, e.target_cell = target;
    }

    [[nodiscard]] std::int32_t cell_of(double x, double y) const {
        const auto cx = std::clamp(static_cast<std::int32_t>(x / cw_), 0, nx_ - 1);
        const auto cy = std::clamp(static_cast<std::int32_t>(y / ch_), 0, ny_ - 1);
        return cy * nx_ + cx;
    }

    [[nodiscard]] bool overlaps_placed(std::int32_t i) const {
        const Disk& di = d_[i];
        const std::int32_t c = cell_of(di.x, di.y), cx = c % nx_, cy = c / nx_;
        for (std::int32_t gy = std::max(cy - 1, 0); gy <= std::min(cy + 1, ny_ - 1); ++gy)
            for (std::int32_t gx = std::max(cx - 1, 0); gx <= std::min(cx + 1, nx_ - 1); ++gx) {
                const auto cell = static_cast<std::size_t>(gy * nx_ + gx);
                for (std::int32_t m = 0; m < in_cell_[cell]; ++m) {
                    const Disk& dk = d_[members_[cell * slots() + m]];
                    const double dx = dk.x - di.x, dy = dk.y - di.y;
                    const double reach = s0_ * (di.r + dk.r);
                    if (dx * dx + dy * dy < reach * reach)
                        return true;
                }
            }
        return false;
    }

    // A cell's disks are the first in_cell_[c] entries of its capacity_ slots in members_; a
    // disk leaves its slot to the cell's last disk. No order is kept: nothing depends on it.
    void insert(std::int32_t i, std::int32_t c) {
        const auto cell = static_cast<std::size_t>(c);
        if (in_cell_[cell] == capacity_)
            widen_cells();
        cell_[i] = c;
        slot_[i] = in_cell_[cell]++;
        members_[cell * slots() + static_cast<std::size_t>(slot_[i])] = i;
    }

    void remove(std::int32_t i) {
        const auto cell = static_cast<std::size_t>(cell_[i]);
        const std::int32_t last = members_[cell * slots() + --in_cell_[cell]];
        members_[cell * slots() + static_cast<std::size_t>(slot_[i])] = last;
        slot_[last] = slot_[i];
    }

    // Twice the slots per cell, and room for the neighbourhood's candidates.
    void widen_cells() {
        const std::size_t cells = in_cell_.size(), wider = 2 * slots();
        std::vector<std::int32_t> members(cells * wider, -1);
        for (std::size_t c = 0; c < cells; ++c)
            std::copy_n(&members_[c * slots()], in_cell_[c], &members[c * wider]);
        members_ = std::move(members);
        capacity_ = static_cast<std::int32_t>(wider);
        candidates_.resize(9 * slots());
    }

    // The neighbours' collision times, c.tau[q] = pair_collision_time of candidate q.
    void neighbour_collision_times(PairCandidates& c, double scale, double growth,
                                   std::size_t n) const {
        // whole registers: the lanes past n read the zeros of a never-touching pair
        const std::size_t padded = (n + 3) / 4 * 4;
        for (std::size_t q = n; q < padded; ++q)
            c.rx[q] = c.ry[q] = c.wx[q] = c.wy[q] = c.radius_sum[q] = 0.0;
        cdem::pair_collision_times(c, scale, growth, padded);
    }

    [[nodiscard]] std::size_t slots() const { return static_cast<std::size_t>(capacity_); }

    std::vector<Disk> d_;
    std::vector<std::uint32_t> count_;
    std::vector<std::int32_t> cell_, slot_; // each disk's cell, and its slot there
    std::vector<std::int32_t> members_, in_cell_;
    std::int32_t capacity_ = 16;
    mutable PairCandidates candidates_;
    double width_, height_, s0_, growth_;
    std::int32_t nx_ = 1, ny_ = 1;
    double cw_ = 0.0, ch_ = 0.0;
};

} // namespace

// pair_collision_time on lanes: every branch computed, the right one selected per lane, with
// the scalar function's operations in its order, so each lane holds its bits (core/lanes.hpp).
// The branches of the scalar function are a coin toss per neighbour (half of them recede);
// selecting instead of branching is what makes the neighbour loop fast.
template <class V>
[[gnu::always_inline]] inline void collision_times_lanes(const PairLanes& c, double scale,
                                                         double growth, std::size_t n) {
    using lanes::load;
    using lanes::select;
    const V zero{}, never = zero + infinity, s = zero + scale, gr = zero + growth;
    for (std::size_t q = 0; q < n; q += lanes::width<V>) {
        const V rx = load<V>(c.rx + q), ry = load<V>(c.ry + q);
        const V wx = load<V>(c.wx + q), wy = load<V>(c.wy + q);
        const V sum = load<V>(c.radius_sum + q);
        const V sigma = s * sum, g = gr * sum;
        const V b = rx * wx + ry * wy - sigma * g;
        const V a = wx * wx + wy * wy - g * g;
        const V cc = rx * rx + ry * ry - sigma * sigma;
        const V disc = b * b - a * cc;
        // b < 0: approaching
        const V approach = select<V>(cc <= zero, zero,
                                     select<V>(disc < zero, never, cc / (-b + lanes::sqrt(disc))));
        // b ≥ 0: receding, caught up by the growth only when a < 0
        const V recede = (b + lanes::sqrt(lanes::max(disc, zero))) / -a;
        lanes::store(c.tau + q, select<V>(b < zero, approach, select<V>(a >= zero, never, recede)));
    }
}

#if defined(CDEM_LANES_AVX2)
[[gnu::target("avx2"), gnu::flatten]] void collision_times_avx2(const PairLanes& c, double scale,
                                                                double growth, std::size_t n) {
    collision_times_lanes<lanes::f64x4>(c, scale, growth, n);
}
#endif

void pair_collision_times(const PairLanes& pairs, double scale, double growth, std::size_t n) {
#if defined(CDEM_LANES_AVX2)
    if (lanes::width_in_use() == 4)
        return collision_times_avx2(pairs, scale, growth, n);
#endif
    collision_times_lanes<lanes::f64x2>(pairs, scale, growth, n);
}

Collision next_collision(const HardDisks& h) {
    // Cells are sized for the largest radius at s = 1, as in the generator: predictions hold
    // for states with scale ≤ 1. The generator's own event loop runs until its first collision:
    // cell crossings are processed for every disk in time order, exactly as when packing.
    System system(h.radius, h.width, h.height, h.scale, h.growth);
    system.set_state(h);
    EventQueue queue(system.size());
    for (std::int32_t i = 0; i < static_cast<std::int32_t>(system.size()); ++i)
        queue.set(system.predict(i, 0.0));
    while (!queue.empty()) {
        const Event e = queue.top();
        if (e.partner == cell_crossing) {
            system.cross(e.disk, e.target_cell, e.time);
            queue.set(system.predict(e.disk, e.time));
            continue;
        }
        if (e.partner >= 0)
            return {e.time, std::min(e.disk, e.partner), std::max(e.disk, e.partner)};
        return {e.time, e.disk, e.partner};
    }
    return {infinity, -1, 0};
}

Collision next_collision_brute_force(const HardDisks& h) {
    Collision best{infinity, -1, 0};
    auto consider = [&](double tau, std::int32_t i, std::int32_t j) {
        if (tau < best.time || (tau == best.time && (i < best.i || (i == best.i && j < best.j))))
            best = {tau, i, j};
    };
    const auto n = static_cast<std::int32_t>(h.x.size());
    for (std::int32_t i = 0; i < n; ++i) {
        const double r = h.scale * h.radius[i], g = h.growth * h.radius[i];
        if (g - h.vx[i] > 0.0)
            consider((h.x[i] - r) / (g - h.vx[i]), i, -1);
        if (g + h.vx[i] > 0.0)
            consider((h.width - h.x[i] - r) / (g + h.vx[i]), i, -2);
        if (g - h.vy[i] > 0.0)
            consider((h.y[i] - r) / (g - h.vy[i]), i, -3);
        if (g + h.vy[i] > 0.0)
            consider((h.height - h.y[i] - r) / (g + h.vy[i]), i, -4);
        for (std::int32_t j = i + 1; j < n; ++j)
            consider(pair_collision_time(h.x[j] - h.x[i], h.y[j] - h.y[i], h.vx[j] - h.vx[i],
                                         h.vy[j] - h.vy[i], h.scale * (h.radius[i] + h.radius[j]),
                                         h.growth * (h.radius[i] + h.radius[j])),
                     i, j);
    }
    return best;
}

double truncated_normal_std_ratio(double a) {
    const boost::math::normal_distribution<double> normal;
    const double mass = 2.0 * boost::math::cdf(normal, a) - 1.0;
    return std::sqrt(1.0 - 2.0 * a * boost::math::pdf(normal, a) / mass);
}

std::vector<double> draw_radii(const PackingSettings& s) {
    const double sigma =
        s.correct_cov ? s.radius_cov / truncated_normal_std_ratio(s.truncation) : s.radius_cov;
    boost::random::mt19937_64 engine(
        seeds::derive(static_cast<std::uint64_t>(s.seed), seeds::packing_radii));
    boost::random::normal_distribution<double> normal(0.0, 1.0);
    std::vector<double> radii(static_cast<std::size_t>(s.disks));
    for (auto& r : radii) {
        double z;
        do {
            z = normal(engine);
        } while (std::abs(z) > s.truncation);
        r = 1.0 + sigma * z;
    }
    return radii;
}

Packing generate_packing(const PackingSettings& s, double density, double thickness) {
    const double sigma =
        s.correct_cov ? s.radius_cov / truncated_normal_std_ratio(s.truncation) : s.radius_cov;
    if (1.0 - s.truncation * sigma <= 0.0)
        throw std::invalid_argument("packing: radius_cov " + std::to_string(s.radius_cov) +
                                    " truncated at " + std::to_string(s.truncation) +
                                    " sigma allows non-positive radii");
    const std::vector<double> radii = draw_radii(s);
    double area = 0.0;
    for (double r : radii)
        area += std::numbers::pi * r * r;
    // The box is sized so that the target compacity is reached exactly at s = 1.
    const double box_area = area / s.target_compacity;
    const double width = std::sqrt(box_area * s.aspect_ratio), height = box_area / width;

    // Start at half size (φ0 = φ/4): random sequential addition is instant there, and the
    // dilute early growth costs few collisions.
    constexpr double s0 = 0.5;
    System system(radii, width, height, s0, s.growth_rate);
    boost::random::mt19937_64 positions(
        seeds::derive(static_cast<std::uint64_t>(s.seed), seeds::packing_positions));
    system.place(positions);
    boost::random::mt19937_64 velocities(
        seeds::derive(static_cast<std::uint64_t>(s.seed), seeds::packing_velocities));
    system.draw_velocities(velocities);

    const auto n = static_cast<std::int32_t>(system.size());
    const double t_end = (1.0 - s0) / s.growth_rate;
    EventQueue queue(system.size());
    auto predict_all = [&](double t) {
        queue.clear();
        for (std::int32_t i = 0; i < n; ++i)
            queue.set(system.predict(i, t));
    };
    predict_all(0.0);

    PackingStats stats{1.0, 0.0, 0, 0, false, sigma};
    const auto rescale_interval = static_cast<std::int64_t>(std::max(1.0, s.rescale_every * n));
    const auto max_collisions = static_cast<std::int64_t>(s.max_collisions_per_disk * n);
    std::int64_t next_rescale = rescale_interval;
    double window_start_scale = s0;
    double t = 0.0;
    while (!queue.empty() && queue.top().time <= t_end) {
        const Event e = queue.top(); // current for its disk: see EventQueue
        ++stats.events;
        t = e.time;
        if (e.partner >= 0) {
            if (e.count_partner != system.count(e.partner)) {
                // The partner changed course: this disk's trajectory still holds, predict again.
                system.advance(e.disk, t);
                queue.set(system.predict(e.disk, t));
                continue;
            }
            system.collide(e.disk, e.partner, t);
            queue.set(system.predict(e.disk, t));
            queue.set(system.predict(e.partner, t));
            ++stats.collisions;
        } else if (e.partner == cell_crossing) {
            system.cross(e.disk, e.target_cell, t);
            queue.set(system.predict(e.disk, t));
        } else {
            system.bounce(e.disk, e.partner, t);
            queue.set(system.predict(e.disk, t));
            ++stats.collisions;
        }
        if (stats.collisions >= max_collisions) {
            stats.jammed = true; // the safety net: jamming that the window test missed
            break;
        }
        if (stats.collisions >= next_rescale) {
            // Collisions of growing disks heat the system (MODEL.md §2, step 6).
            system.rescale_velocities(t);
            predict_all(t);
            // Jamming (MODEL.md §2, step 7): the collision rate diverges, so the scale stops
            // growing from one window of collisions to the next.
            const double scale = system.scale(t);
            if (scale * scale <
                window_start_scale * window_start_scale * (1.0 + s.jamming_tolerance)) {
                stats.jammed = true;
                break;
            }
            window_start_scale = scale;
            next_rescale += rescale_interval;
        }
    }
    const double t_final = stats.jammed ? t : t_end;
    stats.final_scale = system.scale(t_final);

    Packing out;
    out.width = width * s.mean_radius;
    out.height = height * s.mean_radius;
    double disk_area = 0.0;
    for (std::int32_t i = 0; i < n; ++i) {
        system.advance(i, t_final);
        const Disk& d = system.disk(static_cast<std::size_t>(i));
        const double r = stats.final_scale * d.r * s.mean_radius;
        out.particles.add(d.x * s.mean_radius, d.y * s.mean_radius, r, density, thickness);
        disk_area += std::numbers::pi * r * r;
    }
    stats.compacity = disk_area / (out.width * out.height);
    out.stats = stats;
    return out;
}

} // namespace cdem
