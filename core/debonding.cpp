#include "debonding.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace cdem {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double degrees = 180.0 / std::numbers::pi;

// | |p − c| − r |: how far a point is from a fibre's edge.
double edge_distance(const Circle& f, double x, double y) {
    return std::abs(std::hypot(x - f.x, y - f.y) - f.radius);
}

// The fibre a fibre disk belongs to: the one whose edge is nearest, preferring a circle that
// holds the centre (ties to the lowest index).
std::size_t owning_fibre(const std::vector<Circle>& fibres, double x, double y) {
    std::size_t best = 0;
    double best_key = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < fibres.size(); ++k) {
        const double d = std::hypot(x - fibres[k].x, y - fibres[k].y) - fibres[k].radius;
        const double key = d <= 0.0 ? d - fibres[k].radius : d; // inside first, then nearest
        if (key < best_key)
            best = k, best_key = key;
    }
    return best;
}

// The longest circular run of broken bonds of one fibre, in degrees: `sites` are (angle [rad],
// broken) of its interface bonds; each stands for the arc halfway to its neighbours.
double longest_broken_arc(std::vector<std::pair<double, bool>> sites) {
    const std::size_t n = sites.size();
    if (n == 0)
        return 0.0;
    std::sort(sites.begin(), sites.end());
    constexpr double turn = 2.0 * std::numbers::pi;
    std::vector<double> arc(n);
    for (std::size_t k = 0; k < n; ++k) {
        const double before = sites[k].first - sites[(k + n - 1) % n].first;
        const double after = sites[(k + 1) % n].first - sites[k].first;
        arc[k] =
            n == 1 ? turn : 0.5 * (std::fmod(before + turn, turn) + std::fmod(after + turn, turn));
    }
    const bool all_broken =
        std::all_of(sites.begin(), sites.end(), [](const auto& s) { return s.second; });
    if (all_broken)
        return 360.0;
    // start after an intact bond, so that a run across angle 0 is one run
    std::size_t start = 0;
    while (sites[start].second)
        ++start;
    double longest = 0.0, run = 0.0;
    for (std::size_t step = 1; step <= n; ++step) {
        const std::size_t k = (start + step) % n;
        run = sites[k].second ? run + arc[k] : 0.0;
        longest = std::max(longest, run);
    }
    return longest * degrees;
}

struct PathRelation {
    double interface_fraction = nan;
    std::int64_t linked_fibres = 0;
};

PathRelation path_relation(const std::vector<Circle>& fibres, const std::vector<double>& x,
                           const std::vector<double>& y, double band, double step) {
    PathRelation out;
    std::vector<char> linked(fibres.size(), 0);
    double length = 0.0, along = 0.0;
    for (std::size_t s = 0; s + 1 < x.size(); ++s) {
        const double dx = x[s + 1] - x[s], dy = y[s + 1] - y[s];
        const double l = std::hypot(dx, dy);
        const auto pieces = static_cast<std::size_t>(std::max(1.0, std::ceil(l / step)));
        std::size_t near_pieces = 0;
        for (std::size_t k = 0; k < pieces; ++k) {
            const double t = (static_cast<double>(k) + 0.5) / static_cast<double>(pieces);
            const double px = x[s] + t * dx, py = y[s] + t * dy;
            bool near = false;
            for (std::size_t f = 0; f < fibres.size(); ++f)
                if (edge_distance(fibres[f], px, py) <= band)
                    near = true, linked[f] = 1;
            near_pieces += near ? 1 : 0;
        }
        along += near_pieces == pieces
                     ? l
                     : l * static_cast<double>(near_pieces) / static_cast<double>(pieces);
        length += l;
    }
    if (length > 0.0)
        out.interface_fraction = along / length;
    out.linked_fibres = std::count(linked.begin(), linked.end(), char{1});
    return out;
}

} // namespace

DebondingMeasures debonding_measures(const Particles& p, const Bonds& b,
                                     const std::vector<Circle>& fibres,
                                     const std::vector<double>& path_x,
                                     const std::vector<double>& path_y,
                                     const DebondingOptions& options) {
    if (!(options.sample_step > 0.0) || !(options.band >= 0.0) || !(options.debond_arc >= 0.0))
        throw std::invalid_argument("debonding_measures: the sample step must be > 0, the band "
                                    "and the debonded arc >= 0");
    DebondingMeasures out;
    out.fibre_debonded_arc.assign(fibres.size(), 0.0);
    std::vector<std::vector<std::pair<double, bool>>> sites(fibres.size());
    std::int64_t broken = 0, damaged = 0;
    for (std::size_t k = 0; k < b.size(); ++k) {
        if (b.family[k] != BondFamily::interface)
            continue;
        ++out.interface_bonds;
        const bool is_broken = b.state[k] == BondState::broken;
        broken += is_broken ? 1 : 0;
        damaged += is_broken || b.damage[k] > 0.0 ? 1 : 0;
        if (fibres.empty())
            continue;
        const auto i = static_cast<std::size_t>(b.i[k]), j = static_cast<std::size_t>(b.j[k]);
        const std::size_t fibre_disk = p.phase[i] == Phase::fibre ? i : j;
        const std::size_t f = owning_fibre(fibres, p.x0[fibre_disk], p.y0[fibre_disk]);
        const double mx = 0.5 * (p.x0[i] + p.x0[j]), my = 0.5 * (p.y0[i] + p.y0[j]);
        sites[f].emplace_back(std::atan2(my - fibres[f].y, mx - fibres[f].x), is_broken);
    }
    out.debonded_fraction = out.damaged_fraction = nan;
    if (out.interface_bonds > 0) {
        out.debonded_fraction =
            static_cast<double>(broken) / static_cast<double>(out.interface_bonds);
        out.damaged_fraction =
            static_cast<double>(damaged) / static_cast<double>(out.interface_bonds);
    }
    for (std::size_t f = 0; f < fibres.size(); ++f) {
        out.fibre_debonded_arc[f] = longest_broken_arc(std::move(sites[f]));
        out.largest_debonded_arc = std::max(out.largest_debonded_arc, out.fibre_debonded_arc[f]);
        out.debonded_fibres +=
            out.fibre_debonded_arc[f] >= options.debond_arc && out.fibre_debonded_arc[f] > 0.0 ? 1
                                                                                               : 0;
    }
    const PathRelation path =
        path_relation(fibres, path_x, path_y, options.band, options.sample_step);
    out.path_interface_fraction = fibres.empty() ? nan : path.interface_fraction;
    out.linked_fibres = path.linked_fibres;
    return out;
}

} // namespace cdem
