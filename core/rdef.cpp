#include "rdef.hpp"

#include "bond_force.hpp"

namespace cdem {

std::vector<MatrixFailure> rdef_failures(const Particles& p, const ParticleStresses& s,
                                         double strength,
                                         const std::vector<std::uint8_t>& eligible) {
    std::vector<MatrixFailure> out;
    if (strength <= 0.0)
        return out;
    for (std::size_t k = 0; k < p.size(); ++k) {
        if (p.phase[k] != Phase::matrix || !eligible[k])
            continue;
        const double h = hydrostatic(s.xx[k], s.yy[k]);
        if (h > strength)
            out.push_back({static_cast<std::int32_t>(k), h});
    }
    return out;
}

std::vector<BrokenBond> break_bonds_of(Bonds& b, const Particles& p,
                                       const std::vector<std::uint8_t>& failed) {
    std::vector<BrokenBond> out;
    for (std::size_t k = 0; k < b.size(); ++k) {
        if (b.state[k] != BondState::intact)
            continue;
        if (!failed[static_cast<std::size_t>(b.i[k])] && !failed[static_cast<std::size_t>(b.j[k])])
            continue;
        // a damaged interface bond holds (1 − D) of the beam's energy (MODEL.md §7)
        out.push_back(
            {static_cast<std::int32_t>(k), (1.0 - b.damage[k]) * bond_response(b, p, k).energy});
        b.state[k] = BondState::broken;
    }
    return out;
}

} // namespace cdem
