#include "calibration.hpp"

#include "bonds.hpp"
#include "seeds.hpp"
#include "stress.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <sstream>

namespace cdem {

Statistic statistic(const std::vector<double>& values) {
    const auto n = static_cast<double>(values.size());
    if (values.empty())
        return {std::numeric_limits<double>::quiet_NaN(), 0.0};
    double sum = 0.0;
    for (double v : values)
        sum += v;
    const double mean = sum / n;
    double squares = 0.0;
    for (double v : values)
        squares += (v - mean) * (v - mean);
    return {mean, values.size() > 1 ? std::sqrt(squares / (n - 1.0)) : 0.0};
}

AffineFit affine_displacement_fit(const Particles& p) {
    const auto n = static_cast<double>(p.size());
    double mx = 0.0, my = 0.0, mux = 0.0, muy = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k) {
        mx += p.x0[k], my += p.y0[k];
        mux += p.x[k] - p.x0[k], muy += p.y[k] - p.y0[k];
    }
    mx /= n, my /= n, mux /= n, muy /= n;
    // Normal equations of u − ū = A (X − X̄): M = Σ dX dXᵀ, A = (Σ du dXᵀ) M⁻¹.
    double sxx = 0.0, sxy = 0.0, syy = 0.0, ux_x = 0.0, ux_y = 0.0, uy_x = 0.0, uy_y = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k) {
        const double dx = p.x0[k] - mx, dy = p.y0[k] - my;
        const double ux = p.x[k] - p.x0[k] - mux, uy = p.y[k] - p.y0[k] - muy;
        sxx += dx * dx, sxy += dx * dy, syy += dy * dy;
        ux_x += ux * dx, ux_y += ux * dy, uy_x += uy * dx, uy_y += uy * dy;
    }
    const double det = sxx * syy - sxy * sxy;
    return {(ux_x * syy - ux_y * sxy) / det, (ux_y * sxx - ux_x * sxy) / det,
            (uy_x * syy - uy_y * sxy) / det, (uy_y * sxx - uy_x * sxy) / det};
}

void set_beams(Bonds& b, const Particles& p, double modulus, double radius_ratio) {
    for (std::size_t k = 0; k < b.size(); ++k) {
        const auto section =
            circular_section(radius_ratio, p.radius[static_cast<std::size_t>(b.i[k])],
                             p.radius[static_cast<std::size_t>(b.j[k])]);
        set_beam(b, k, {modulus, section.area, section.second_moment});
    }
}

std::int64_t calibration_packing_seed(const CalibrationSettings& c, std::int64_t k) {
    // packing.seed accepts [0, 9e18]
    constexpr std::uint64_t seed_range = 9'000'000'000'000'000'000ULL;
    return static_cast<std::int64_t>(seeds::derive(static_cast<std::uint64_t>(c.seed),
                                                   seeds::calibration_packing,
                                                   static_cast<std::uint64_t>(k)) %
                                     seed_range);
}

ElasticResponse elastic_response(const TensionResult& r) {
    const CurveSample& last = r.curve.back();
    const Particles& p = r.final_state.particles;
    const AffineFit fit = affine_displacement_fit(p);
    double peak = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < p.size(); ++k)
        if (p.phase[k] == Phase::matrix && p.held[k] == 0)
            peak = std::max(peak, hydrostatic(r.stresses.xx[k], r.stresses.yy[k]));
    return {r.youngs_modulus,
            r.poisson_ratio,
            last.stress / fit.xx,
            -fit.yy / fit.xx,
            peak > 0.0 ? last.stress / peak : std::numeric_limits<double>::quiet_NaN(),
            r.unbalanced_force_ratio,
            r.reaction_mismatch};
}

namespace {

class Calibrator {
  public:
    Calibrator(const RunSettings& s, const CalibrationProgress& progress)
        : s_(s), c_(s.calibration), progress_(progress) {}

    CalibrationResult run() {
        CalibrationResult out;
        const auto K = static_cast<std::size_t>(c_.packings);
        const auto P = static_cast<std::size_t>(c_.sweep_points);
        total_ =
            static_cast<std::int64_t>(K * (1 + P + static_cast<std::size_t>(c_.refine_iterations)));
        specimens_.resize(K);
        out.packings.resize(K);
#pragma omp parallel for schedule(dynamic)
        for (std::size_t k = 0; k < K; ++k) {
            RunSettings sk = s_;
            sk.specimen.kind = "packing";
            sk.packing.seed = calibration_packing_seed(c_, static_cast<std::int64_t>(k));
            specimens_[k] = build_specimen(sk);
            out.packings[k] = {sk.packing.seed, specimen_quality(specimens_[k])};
            tick();
        }

        // The sweep: r̃ evenly spaced over [min, max].
        std::vector<double> radii(P);
        for (std::size_t q = 0; q < P; ++q)
            radii[q] = P == 1 ? c_.radius_ratio_min
                              : c_.radius_ratio_min + (c_.radius_ratio_max - c_.radius_ratio_min) *
                                                          static_cast<double>(q) /
                                                          static_cast<double>(P - 1);
        const auto sweep = evaluate(radii);
        out.sweep = curves(radii, sweep, false);

        // Bracket ḡ = ν from the sweep.
        std::vector<double> g_mean(P);
        for (std::size_t q = 0; q < P; ++q)
            g_mean[q] = mean_poisson(sweep[q]);
        const double nu = c_.poisson_ratio;
        std::size_t bracket = P;
        for (std::size_t q = 0; q + 1 < P; ++q)
            if ((g_mean[q] - nu) * (g_mean[q + 1] - nu) <= 0.0) {
                bracket = q;
                break;
            }
        if (bracket == P) {
            const auto [lo, hi] = std::minmax_element(g_mean.begin(), g_mean.end());
            std::ostringstream why;
            why << "the target Poisson ratio " << nu << " is outside the swept range of g(r̃) = ["
                << *lo << ", " << *hi << "] for r̃ in [" << c_.radius_ratio_min << ", "
                << c_.radius_ratio_max << "]; widen calibration.radius_ratio_min/max (MODEL.md §5)";
            out.failure = why.str();
            return out;
        }

        // Regula falsi (Illinois) on fresh solves at every candidate.
        double a = radii[bracket], b = radii[bracket + 1];
        double ga = g_mean[bracket] - nu, gb = g_mean[bracket + 1] - nu;
        double best_r = std::abs(ga) < std::abs(gb) ? a : b;
        std::vector<ElasticResponse> best =
            std::abs(ga) < std::abs(gb) ? sweep[bracket] : sweep[bracket + 1];
        double best_error = std::min(std::abs(ga), std::abs(gb));
        std::vector<double> tried;
        std::vector<std::vector<ElasticResponse>> tried_responses;
        for (std::int64_t it = 0; it < c_.refine_iterations && best_error > c_.poisson_tolerance;
             ++it) {
            const double r = (ga == gb) ? 0.5 * (a + b) : b - gb * (b - a) / (gb - ga);
            auto response = evaluate({r}).front();
            const double gr = mean_poisson(response) - nu;
            tried.push_back(r);
            tried_responses.push_back(response);
            if (std::abs(gr) < best_error)
                best_error = std::abs(gr), best_r = r, best = response;
            // Illinois: keep the bracket, halving the retained end's value when it is kept twice.
            if (gr * gb < 0.0)
                a = b, ga = gb;
            else
                ga *= 0.5;
            b = r, gb = gr;
        }
        out.refinement = curves(tried, tried_responses, true);
        if (best_error > c_.poisson_tolerance) {
            std::ostringstream why;
            why << "the Poisson ratio did not converge: |ḡ − ν| = " << best_error << " > "
                << c_.poisson_tolerance << " after " << c_.refine_iterations
                << " refinements; raise calibration.refine_iterations or the tolerance";
            out.failure = why.str();
        }

        // E_μ from f̄ at r̃*, then everything achieved with the calibrated parameters: by
        // linearity in E_μ, E_M,k = E_μ f_k.
        const bool affine = c_.strain_measure == "affine";
        std::vector<double> f(K), E(K), nu_k(K), E_aff(K), nu_aff(K), s_k(K);
        for (std::size_t k = 0; k < K; ++k)
            f[k] = (affine ? best[k].youngs_modulus_affine : best[k].youngs_modulus) /
                   reference_modulus();
        const double f_mean = statistic(f).mean;
        out.radius_ratio = best_r;
        out.beam_modulus = c_.youngs_modulus / f_mean;
        const double scale = out.beam_modulus / reference_modulus();
        for (std::size_t k = 0; k < K; ++k) {
            E[k] = best[k].youngs_modulus * scale;
            nu_k[k] = best[k].poisson_ratio;
            E_aff[k] = best[k].youngs_modulus_affine * scale;
            nu_aff[k] = best[k].poisson_ratio_affine;
            s_k[k] = best[k].strength_factor;
        }
        out.youngs_modulus = statistic(E);
        out.poisson_ratio = statistic(nu_k);
        out.youngs_modulus_affine = statistic(E_aff);
        out.poisson_ratio_affine = statistic(nu_aff);
        out.strength_factor = s_k;
        if (c_.tensile_strength > 0.0) {
            out.strength = c_.tensile_strength / statistic(s_k).mean;
            std::vector<double> achieved(K);
            for (std::size_t k = 0; k < K; ++k)
                achieved[k] = out.strength * s_k[k];
            out.tensile_strength = statistic(achieved);
        }
        out.ok = out.failure.empty();
        if (progress_)
            progress_(total_, total_);
        return out;
    }

  private:
    double reference_modulus() const {
        return c_.youngs_modulus;
    }

    double mean_poisson(const std::vector<ElasticResponse>& r) const {
        std::vector<double> v;
        for (const auto& e : r)
            v.push_back(c_.strain_measure == "affine" ? e.poisson_ratio_affine : e.poisson_ratio);
        return statistic(v).mean;
    }

    // One tension test per (radius ratio, packing), E_μ at the target modulus.
    std::vector<std::vector<ElasticResponse>> evaluate(const std::vector<double>& radii) {
        const std::size_t K = specimens_.size(), n = radii.size() * K;
        std::vector<std::vector<ElasticResponse>> out(radii.size(),
                                                      std::vector<ElasticResponse>(K));
#pragma omp parallel for schedule(dynamic)
        for (std::size_t t = 0; t < n; ++t) {
            const std::size_t q = t / K, k = t % K;
            Specimen sp = specimens_[k];
            set_beams(sp.bonds, sp.particles, reference_modulus(), radii[q]);
            out[q][k] = elastic_response(run_uniaxial_tension(s_, std::move(sp)));
            tick();
        }
        return out;
    }

    CalibrationCurves curves(const std::vector<double>& radii,
                             const std::vector<std::vector<ElasticResponse>>& r,
                             bool refinement) const {
        CalibrationCurves c;
        c.refinement = refinement;
        c.radius_ratio = radii;
        for (const auto& point : r)
            for (const auto& e : point) {
                c.modulus_ratio.push_back(e.youngs_modulus / reference_modulus());
                c.poisson_ratio.push_back(e.poisson_ratio);
                c.modulus_ratio_affine.push_back(e.youngs_modulus_affine / reference_modulus());
                c.poisson_ratio_affine.push_back(e.poisson_ratio_affine);
                c.unbalanced_force_ratio.push_back(e.unbalanced_force_ratio);
            }
        return c;
    }

    void tick() {
        const std::int64_t done = ++done_;
        if (progress_) {
#pragma omp critical(cdem_calibration_progress)
            progress_(std::min(done, total_), total_);
        }
    }

    const RunSettings& s_;
    const CalibrationSettings& c_;
    const CalibrationProgress& progress_;
    std::vector<Specimen> specimens_;
    std::atomic<std::int64_t> done_{0};
    std::int64_t total_ = 0;
};

} // namespace

CalibrationResult calibrate(const RunSettings& s, const CalibrationProgress& progress) {
    return Calibrator(s, progress).run();
}

} // namespace cdem
