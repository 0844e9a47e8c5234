#include "hole_concentration.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace cdem {

namespace {

struct Normalised {
    double r_over_a, theta, value;
};

struct LinearFit {
    double c0, c1, c2, residual; // residual: sum of squares
};

// Least squares of value ≈ c0 + q (c1 cos 2θ + c2 sin 2θ), q = (a/r)^p: 3 × 3 normal equations.
LinearFit fit_linear(const std::vector<Normalised>& s, double p) {
    double M[3][3] = {}, rhs[3] = {};
    for (const auto& e : s) {
        const double q = std::pow(e.r_over_a, -p);
        const double basis[3] = {1.0, q * std::cos(2.0 * e.theta), q * std::sin(2.0 * e.theta)};
        for (int i = 0; i < 3; ++i) {
            rhs[i] += basis[i] * e.value;
            for (int j = 0; j < 3; ++j)
                M[i][j] += basis[i] * basis[j];
        }
    }
    // Cramer's rule: the system is 3 × 3 and well conditioned for an annulus of samples.
    auto det3 = [](const double A[3][3]) {
        return A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
               A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
               A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
    };
    const double det = det3(M);
    double c[3];
    for (int k = 0; k < 3; ++k) {
        double A[3][3];
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                A[i][j] = j == k ? rhs[i] : M[i][j];
        c[k] = det3(A) / det;
    }
    double residual = 0.0;
    for (const auto& e : s) {
        const double q = std::pow(e.r_over_a, -p);
        const double model =
            c[0] + q * (c[1] * std::cos(2.0 * e.theta) + c[2] * std::sin(2.0 * e.theta));
        residual += (e.value - model) * (e.value - model);
    }
    return {c[0], c[1], c[2], residual};
}

} // namespace

ConcentrationFit fit_hole_concentration(const std::vector<HoleSample>& samples, double cx,
                                        double cy, double a, double far_field, double r_min,
                                        double r_max) {
    constexpr double pi = std::numbers::pi;
    std::vector<Normalised> ring;
    ConcentrationFit out{};
    double edge_sum = 0.0;
    for (const auto& s : samples) {
        const double dx = s.x - cx, dy = s.y - cy, r = std::hypot(dx, dy);
        const double theta = std::atan2(dy, dx), value = s.value / far_field;
        if (r >= r_min && r <= r_max) {
            ring.push_back({r / a, theta, value});
        } else if (r < r_min) {
            // distance of θ from ±90°
            const double off = std::abs(std::abs(theta) - 0.5 * pi);
            if (off < pi / 12.0)
                edge_sum += value, ++out.edge_samples;
        }
    }
    out.samples = static_cast<std::int64_t>(ring.size());
    out.edge_mean = out.edge_samples ? edge_sum / static_cast<double>(out.edge_samples)
                                     : std::numeric_limits<double>::quiet_NaN();
    if (ring.size() < 4) {
        out.far_field = out.amplitude = out.exponent = out.peak = out.peak_angle =
            out.residual_std = std::numeric_limits<double>::quiet_NaN();
        return out;
    }
    // Golden-section search of the exponent on [0.25, 6]: the residual is unimodal in p for
    // fields of this form.
    const double golden = 0.5 * (std::sqrt(5.0) - 1.0);
    double lo = 0.25, hi = 6.0;
    double x1 = hi - golden * (hi - lo), x2 = lo + golden * (hi - lo);
    double f1 = fit_linear(ring, x1).residual, f2 = fit_linear(ring, x2).residual;
    for (int it = 0; it < 80 && hi - lo > 1e-6; ++it) {
        if (f1 < f2) {
            hi = x2, x2 = x1, f2 = f1;
            x1 = hi - golden * (hi - lo), f1 = fit_linear(ring, x1).residual;
        } else {
            lo = x1, x1 = x2, f1 = f2;
            x2 = lo + golden * (hi - lo), f2 = fit_linear(ring, x2).residual;
        }
    }
    out.exponent = 0.5 * (lo + hi);
    const LinearFit fit = fit_linear(ring, out.exponent);
    out.far_field = fit.c0;
    out.amplitude = std::hypot(fit.c1, fit.c2);
    out.free_peak = fit.c0 + out.amplitude;
    // c1 cos 2θ + c2 sin 2θ = A cos(2θ − ψ), ψ = atan2(c2, c1): largest at θ = ψ/2 (mod π).
    double angle = 0.5 * std::atan2(fit.c2, fit.c1) * 180.0 / pi;
    if (angle < 0.0)
        angle += 180.0;
    out.peak_angle = angle;
    out.residual_std = std::sqrt(fit.residual / static_cast<double>(ring.size()));
    const LinearFit kirsch = fit_linear(ring, 2.0);
    out.peak = kirsch.c0 + std::hypot(kirsch.c1, kirsch.c2);

    return out;
}

} // namespace cdem
