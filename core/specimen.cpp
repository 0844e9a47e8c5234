#include "specimen.hpp"

#include "lattice.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>

namespace cdem {

namespace {

struct Candidate {
    double gap; // [R̄]
    std::int32_t i, j;
};

std::vector<std::int64_t> degrees(std::size_t n, const std::vector<Pair>& pairs) {
    std::vector<std::int64_t> d(n, 0);
    for (const auto& [i, j] : pairs)
        ++d[i], ++d[j];
    return d;
}

// Pairs of the first `count` candidates (and any tied with the last), then rattlers bonded to
// their nearest unbonded neighbours. Returns the pairs and sets ε, rattlers, rattler bonds.
std::vector<Pair> select(const std::vector<Candidate>& sorted, std::size_t count, std::size_t n,
                         bool bond_rattlers, BondingReport& report) {
    std::size_t end = std::min(count, sorted.size());
    report.gap_tolerance = end ? sorted[end - 1].gap : 0.0;
    while (end < sorted.size() && sorted[end].gap <= report.gap_tolerance)
        ++end;
    std::vector<char> chosen(sorted.size(), 0);
    std::fill(chosen.begin(), chosen.begin() + static_cast<std::ptrdiff_t>(end), 1);
    std::vector<std::int64_t> degree(n, 0);
    for (std::size_t c = 0; c < end; ++c)
        ++degree[sorted[c].i], ++degree[sorted[c].j];
    report.rattlers = std::count_if(degree.begin(), degree.end(), [](auto d) { return d < 2; });
    report.rattler_bonds = 0;
    if (bond_rattlers) {
        // In gap order, so each rattler gets its nearest neighbours; disks in id order would
        // give the same bonds, since a candidate is taken only while one end still needs it.
        for (std::size_t c = end; c < sorted.size(); ++c) {
            const auto& k = sorted[c];
            if (degree[k.i] < 2 || degree[k.j] < 2) {
                chosen[c] = 1;
                ++degree[k.i], ++degree[k.j];
                ++report.rattler_bonds;
            }
        }
    }
    std::vector<Pair> pairs;
    for (std::size_t c = 0; c < sorted.size(); ++c)
        if (chosen[c])
            pairs.emplace_back(sorted[c].i, sorted[c].j);
    std::sort(pairs.begin(), pairs.end());
    return pairs;
}

// Drops disks with fewer than 2 bonds until none is left; renumbers disks and pairs.
std::vector<Pair> remove_rattlers(Particles& p, std::vector<Pair> pairs, BondingReport& report) {
    std::vector<char> keep(p.size(), 1);
    for (bool changed = true; changed;) {
        changed = false;
        const auto degree = degrees(p.size(), pairs);
        for (std::size_t k = 0; k < p.size(); ++k)
            if (keep[k] && degree[k] < 2)
                keep[k] = 0, changed = true;
        std::erase_if(pairs, [&](const Pair& q) { return !keep[q.first] || !keep[q.second]; });
    }
    std::vector<std::int32_t> new_id(p.size(), -1);
    std::int32_t next = 0;
    for (std::size_t k = 0; k < p.size(); ++k)
        if (keep[k])
            new_id[k] = next++;
    Particles kept = p.subset(keep);
    report.removed = static_cast<std::int64_t>(p.size() - kept.size());
    p = std::move(kept);
    for (auto& [i, j] : pairs)
        i = new_id[i], j = new_id[j];
    return pairs;
}

} // namespace

std::vector<Pair> choose_bonds(Particles& p, const BondingSettings& s, BondingReport& report) {
    report = {s.gap_tolerance, 0, 0, 0};
    const double r_mean = mean_radius(p);
    const bool by_coordination = s.target_coordination > 0.0;
    const std::size_t n = p.size();
    const auto target = static_cast<std::size_t>(
        std::llround(s.target_coordination * static_cast<double>(n) / 2.0));
    // Candidates: pairs within ε when ε is given; for a target coordination, pairs within half a
    // mean radius (a jammed packing's neighbours are far closer), widened until there are enough.
    std::vector<Candidate> sorted;
    for (double reach = by_coordination ? 0.5 : s.gap_tolerance;; reach *= 2.0) {
        sorted.clear();
        for (const auto& [i, j] : close_pairs(p, reach * r_mean)) {
            const double d = std::hypot(p.x[j] - p.x[i], p.y[j] - p.y[i]);
            sorted.push_back({(d - p.radius[i] - p.radius[j]) / r_mean, i, j});
        }
        if (!by_coordination || sorted.size() >= target || reach > 4.0)
            break;
    }
    std::sort(sorted.begin(), sorted.end(), [](const Candidate& a, const Candidate& b) {
        if (a.gap != b.gap)
            return a.gap < b.gap;
        return a.i != b.i ? a.i < b.i : a.j < b.j;
    });
    const bool bond_rattlers = s.rattlers == "bond";
    std::vector<Pair> pairs;
    if (by_coordination) {
        // Rattler bonds come on top of the closest `count` pairs, so the total is not `count`:
        // bisect for the largest count whose total stays within the target (the total grows with
        // the count, up to the odd rattler bond).
        std::size_t low = 0, high = std::min(target, sorted.size());
        while (low < high) {
            const std::size_t mid = (low + high + 1) / 2;
            if (select(sorted, mid, n, bond_rattlers, report).size() <= target)
                low = mid;
            else
                high = mid - 1;
        }
        pairs = select(sorted, low, n, bond_rattlers, report);
    } else {
        pairs = select(sorted, sorted.size(), n, bond_rattlers, report);
        report.gap_tolerance = s.gap_tolerance;
    }
    if (!bond_rattlers)
        pairs = remove_rattlers(p, std::move(pairs), report);
    return pairs;
}

FamilyMaterials family_materials(const RunSettings& s) {
    const BeamMaterial matrix{s.matrix.beam_modulus, s.matrix.beam_radius_ratio};
    const BeamMaterial fibre{s.fibre.beam_modulus, s.fibre.beam_radius_ratio};
    const auto rule = interface_beam_from_name(s.interface.beam);
    if (!rule)
        throw std::invalid_argument("interface.beam = \"" + s.interface.beam +
                                    "\": accepted series, harmonic");
    return {matrix, fibre, interface_material(*rule, matrix, fibre)};
}

void set_phase_densities(Particles& p, const RunSettings& s) {
    for (std::size_t k = 0; k < p.size(); ++k) {
        const double rho = p.phase[k] == Phase::fibre ? s.fibre.density : s.matrix.density;
        const double r = p.radius[k];
        p.mass[k] = rho * std::numbers::pi * r * r * s.specimen.thickness;
        p.inertia[k] = 0.5 * p.mass[k] * r * r;
    }
}

Specimen specimen_from_disks(Particles disks, const Box& box, const std::vector<Pair>& pairs,
                             const RunSettings& s) {
    Specimen out{};
    out.particles = std::move(disks);
    out.box = box;
    out.packed = true;
    out.fibres = measure_layout({}, out.box);
    out.bonding = {0.0, 0, 0, 0};
    set_phase_densities(out.particles, s);
    add_beams(out.particles, pairs, family_materials(s), out.bonds);
    return out;
}

Specimen build_specimen(const RunSettings& s) {
    if (s.specimen.kind == "file")
        throw std::invalid_argument("specimen.kind = \"file\": load the packing with "
                                    "io::read_packing_file and call specimen_from_disks");
    Specimen out{};
    double r_mean = 0.0;
    if (s.specimen.kind == "packing") {
        Packing packing = generate_packing(s.packing, s.matrix.density, s.specimen.thickness);
        out.particles = std::move(packing.particles);
        out.box = {0.0, 0.0, packing.width, packing.height};
        out.packed = true;
        out.packing = packing.stats;
        r_mean = s.packing.mean_radius;
    } else {
        out.particles =
            triangular_lattice({s.specimen.columns, s.specimen.rows, s.specimen.disk_radius,
                                s.matrix.density, s.specimen.thickness});
        const double R = s.specimen.disk_radius;
        out.box = {0.0, 0.0, 2.0 * R * static_cast<double>(s.specimen.columns),
                   R * (2.0 + std::sqrt(3.0) * static_cast<double>(s.specimen.rows - 1))};
        r_mean = R;
    }
    if (s.hole.radius_ratio > 0.0) {
        out.holes.push_back({out.box.xmin + s.hole.x * out.box.width(),
                             out.box.ymin + s.hole.y * out.box.height(),
                             s.hole.radius_ratio * out.box.width()});
        out.particles = remove_disks_in_holes(out.particles, out.holes);
    }
    if (s.fibres.arrangement != "none") {
        out.fibres = generate_fibre_layout(fibre_layout_settings(s.fibres, r_mean), out.box,
                                           static_cast<std::uint64_t>(s.fibres.seed));
        assign_fibre_phase(out.particles, out.fibres.fibres);
    } else {
        out.fibres = measure_layout({}, out.box);
    }
    BondingSettings bonding = s.bonding;
    if (!out.packed)
        bonding.target_coordination = 0.0; // a lattice bonds its contacts
    const auto pairs = choose_bonds(out.particles, bonding, out.bonding);
    set_phase_densities(out.particles, s);
    add_beams(out.particles, pairs, family_materials(s), out.bonds);
    return out;
}

SpecimenQuality specimen_quality(const Specimen& sp) {
    const Particles& p = sp.particles;
    const Bonds& b = sp.bonds;
    SpecimenQuality q{};
    q.disks = static_cast<std::int64_t>(p.size());
    q.bonds = static_cast<std::int64_t>(b.size());
    // Two passes for the spread: sum of squares minus square of sums cancels catastrophically
    // for nearly equal radii (a lattice's CoV would come out 1e-7 instead of 0).
    double area = 0.0, sum = 0.0;
    for (double r : p.radius)
        area += std::numbers::pi * r * r, sum += r;
    double solid = sp.box.width() * sp.box.height();
    for (const auto& h : sp.holes)
        solid -= std::numbers::pi * h.radius * h.radius;
    q.compacity = area / solid;
    const double n = static_cast<double>(std::max<std::size_t>(p.size(), 1));
    q.radius_mean = sum / n;
    double squares = 0.0;
    for (double r : p.radius)
        squares += (r - q.radius_mean) * (r - q.radius_mean);
    q.radius_cov = std::sqrt(squares / n) / q.radius_mean;
    q.coordination_mean = 2.0 * static_cast<double>(b.size()) / n;
    std::vector<Pair> pairs;
    for (std::size_t k = 0; k < b.size(); ++k)
        pairs.emplace_back(b.i[k], b.j[k]);
    const auto degree = degrees(p.size(), pairs);
    const std::int64_t max_degree =
        degree.empty() ? 0 : *std::max_element(degree.begin(), degree.end());
    q.coordination_histogram.assign(static_cast<std::size_t>(max_degree + 1), 0);
    for (auto d : degree)
        ++q.coordination_histogram[static_cast<std::size_t>(d)];
    for (std::size_t k = 0; k < b.size(); ++k) {
        q.fabric_xx += b.dir0_x[k] * b.dir0_x[k];
        q.fabric_xy += b.dir0_x[k] * b.dir0_y[k];
        q.fabric_yy += b.dir0_y[k] * b.dir0_y[k];
    }
    const double m = static_cast<double>(std::max<std::size_t>(b.size(), 1));
    q.fabric_xx /= m, q.fabric_xy /= m, q.fabric_yy /= m;
    // Eigenvalue difference of the symmetric 2 × 2 fabric tensor.
    q.fabric_anisotropy = std::hypot(q.fabric_xx - q.fabric_yy, 2.0 * q.fabric_xy);
    q.rattlers = sp.bonding.rattlers;
    q.gap_tolerance = sp.bonding.gap_tolerance;
    const double r_mean = q.radius_mean;
    for (const auto& [i, j] : close_pairs(p, 0.0)) {
        const double d = std::hypot(p.x[j] - p.x[i], p.y[j] - p.y[i]);
        q.max_overlap = std::max(q.max_overlap, (p.radius[i] + p.radius[j] - d) / r_mean);
    }
    const PhaseReport phases = phase_report(p, sp.fibres.fibres);
    q.fibre_fraction_disks = phases.fibre_fraction_disks;
    q.fibre_fraction_circles = sp.fibres.fraction_of_box;
    q.n_fibres = phases.n_fibres;
    q.min_fibre_gap = sp.fibres.min_gap;
    return q;
}

} // namespace cdem
