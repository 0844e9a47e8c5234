#include "bonding.hpp"

#include <algorithm>
#include <cmath>

namespace cdem {

namespace {
bool within_gap(const Particles& p, std::size_t a, std::size_t b, double max_gap) {
    const double dx = p.x[b] - p.x[a], dy = p.y[b] - p.y[a];
    const double reach = p.radius[a] + p.radius[b] + max_gap;
    return dx * dx + dy * dy <= reach * reach;
}
} // namespace

std::vector<Pair> close_pairs_brute_force(const Particles& p, double max_gap) {
    std::vector<Pair> pairs;
    for (std::size_t a = 0; a < p.size(); ++a)
        for (std::size_t b = a + 1; b < p.size(); ++b)
            if (within_gap(p, a, b, max_gap))
                pairs.emplace_back(static_cast<std::int32_t>(a), static_cast<std::int32_t>(b));
    return pairs;
}

DiskExtent disk_extent(const Particles& p) {
    DiskExtent e{p.x[0], p.x[0], p.y[0], p.y[0], 0.0};
    for (std::size_t k = 0; k < p.size(); ++k) {
        e.xmin = std::min(e.xmin, p.x[k]);
        e.xmax = std::max(e.xmax, p.x[k]);
        e.ymin = std::min(e.ymin, p.y[k]);
        e.ymax = std::max(e.ymax, p.y[k]);
        e.rmax = std::max(e.rmax, p.radius[k]);
    }
    return e;
}

std::vector<Pair> close_pairs(const Particles& p, double max_gap) {
    const std::size_t n = p.size();
    if (n < 2)
        return {};
    const auto [xmin, xmax, ymin, ymax, rmax] = disk_extent(p);
    const double cell = 2.0 * rmax + std::max(max_gap, 0.0);
    const auto nx = static_cast<std::int64_t>((xmax - xmin) / cell) + 1;
    const auto ny = static_cast<std::int64_t>((ymax - ymin) / cell) + 1;
    auto cell_of = [&](std::size_t k) {
        const auto cx =
            std::min<std::int64_t>(static_cast<std::int64_t>((p.x[k] - xmin) / cell), nx - 1);
        const auto cy =
            std::min<std::int64_t>(static_cast<std::int64_t>((p.y[k] - ymin) / cell), ny - 1);
        return std::pair{cx, cy};
    };
    // Counting sort of particle ids by cell: `start` indexes `sorted`, ids ascending within a cell.
    std::vector<std::int64_t> start(static_cast<std::size_t>(nx * ny + 1), 0);
    for (std::size_t k = 0; k < n; ++k) {
        const auto [cx, cy] = cell_of(k);
        ++start[static_cast<std::size_t>(cy * nx + cx + 1)];
    }
    for (std::size_t c = 1; c < start.size(); ++c)
        start[c] += start[c - 1];
    std::vector<std::int32_t> sorted(n);
    std::vector<std::int64_t> fill(start.begin(), start.end() - 1);
    for (std::size_t k = 0; k < n; ++k) {
        const auto [cx, cy] = cell_of(k);
        sorted[static_cast<std::size_t>(fill[static_cast<std::size_t>(cy * nx + cx)]++)] =
            static_cast<std::int32_t>(k);
    }
    std::vector<Pair> pairs;
    for (std::size_t a = 0; a < n; ++a) {
        const auto [cx, cy] = cell_of(a);
        for (std::int64_t gy = std::max<std::int64_t>(cy - 1, 0); gy <= std::min(cy + 1, ny - 1);
             ++gy)
            for (std::int64_t gx = std::max<std::int64_t>(cx - 1, 0);
                 gx <= std::min(cx + 1, nx - 1); ++gx) {
                const auto c = static_cast<std::size_t>(gy * nx + gx);
                for (auto s = start[c]; s < start[c + 1]; ++s) {
                    const auto b = static_cast<std::size_t>(sorted[static_cast<std::size_t>(s)]);
                    if (b > a && within_gap(p, a, b, max_gap))
                        pairs.emplace_back(static_cast<std::int32_t>(a),
                                           static_cast<std::int32_t>(b));
                }
            }
    }
    std::sort(pairs.begin(), pairs.end());
    return pairs;
}

std::optional<InterfaceBeam> interface_beam_from_name(std::string_view name) {
    if (name == "series")
        return InterfaceBeam::series;
    if (name == "harmonic")
        return InterfaceBeam::harmonic;
    return std::nullopt;
}

const char* interface_beam_name(InterfaceBeam rule) {
    return rule == InterfaceBeam::series ? "series" : "harmonic";
}

namespace {
// E r̃² and E r̃⁴: what S and I are, over π R̄² and π R̄⁴/4, times E.
double axial_rigidity(const BeamMaterial& m) {
    return m.modulus * m.radius_ratio * m.radius_ratio;
}
double bending_rigidity(const BeamMaterial& m) {
    const double r2 = m.radius_ratio * m.radius_ratio;
    return m.modulus * r2 * r2;
}
} // namespace

BeamMaterial series_interface(const BeamMaterial& matrix, const BeamMaterial& fibre) {
    const double axial = harmonic_mean(axial_rigidity(matrix), axial_rigidity(fibre));
    const double bending = harmonic_mean(bending_rigidity(matrix), bending_rigidity(fibre));
    const double r2 = bending / axial;
    return {axial / r2, std::sqrt(r2)};
}

BeamMaterial interface_material(InterfaceBeam rule, const BeamMaterial& matrix,
                                const BeamMaterial& fibre) {
    return rule == InterfaceBeam::series ? series_interface(matrix, fibre)
                                         : harmonic_interface(matrix, fibre);
}

double interface_area_per_section(const BeamMaterial& matrix, const BeamMaterial& fibre,
                                  const BeamMaterial& interface, double matrix_youngs_modulus,
                                  double fibre_youngs_modulus) {
    // A_b and S both over π R̄²: H(E_μm r̃_m², E_μf r̃_f²)/H(E_m, E_f) and r̃².
    const double area = harmonic_mean(axial_rigidity(matrix), axial_rigidity(fibre)) /
                        harmonic_mean(matrix_youngs_modulus, fibre_youngs_modulus);
    return area / (interface.radius_ratio * interface.radius_ratio);
}

void add_beams(const Particles& p, const std::vector<Pair>& pairs, const FamilyMaterials& materials,
               Bonds& bonds) {
    for (const auto& [i, j] : pairs) {
        const BondFamily family = family_of(p.phase[i], p.phase[j]);
        const BeamMaterial& material = materials.of(family);
        const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
        const double length = std::sqrt(dx * dx + dy * dy);
        const auto section = circular_section(material.radius_ratio, p.radius[i], p.radius[j]);
        const BeamSection beam{material.modulus, section.area, section.second_moment};
        const BeamStiffness stiffness = beam_stiffness(beam, length); // as set_beam makes them
        bonds.i.push_back(i);
        bonds.j.push_back(j);
        bonds.length0.push_back(length);
        bonds.dir0_x.push_back(dx / length);
        bonds.dir0_y.push_back(dy / length);
        bonds.phi_i0.push_back(p.phi[i]);
        bonds.phi_j0.push_back(p.phi[j]);
        bonds.axial_stiffness.push_back(stiffness.axial);
        bonds.bending_stiffness.push_back(stiffness.bending);
        bonds.beam.modulus.push_back(beam.modulus);
        bonds.beam.area.push_back(beam.area);
        bonds.beam.second_moment.push_back(beam.second_moment);
        bonds.state.push_back(BondState::intact);
        bonds.family.push_back(family);
        bonds.damage.push_back(0.0);
        bonds.kappa.push_back(0.0);
        bonds.dissipated.push_back(0.0);
    }
}

double mean_radius(const Particles& p) {
    double s = 0.0;
    for (double r : p.radius)
        s += r;
    return p.size() ? s / static_cast<double>(p.size()) : 0.0;
}

} // namespace cdem
