#include "material_file.hpp"

#include "keys.hpp"

#include <cmath>
#include <sstream>

namespace cdem::config {

namespace {

std::string toml_stat(const Statistic& s) {
    return "{ mean = " + format_number(s.mean) + ", std = " + format_number(s.std) + " }";
}

std::string json_number(double v) {
    return std::isfinite(v) ? format_number(v) : "null";
}

std::string json_stat(const Statistic& s) {
    return "{\"mean\": " + json_number(s.mean) + ", \"std\": " + json_number(s.std) + "}";
}

Statistic quality_stat(const CalibrationResult& r, double SpecimenQuality::*field) {
    std::vector<double> v;
    for (const auto& p : r.packings)
        v.push_back(p.quality.*field);
    return statistic(v);
}

Statistic disks_stat(const CalibrationResult& r) {
    std::vector<double> v;
    for (const auto& p : r.packings)
        v.push_back(static_cast<double>(p.quality.disks));
    return statistic(v);
}

} // namespace

std::string material_toml(const MaterialRecord& m) {
    const RunSettings& s = *m.settings;
    const CalibrationResult& r = *m.result;
    const CalibrationSettings& c = s.calibration;
    std::ostringstream o;
    o << "# cdem material " << quote_string(m.name)
      << ": calibrated micro parameters of the cohesive beams (MODEL.md §5).\n"
      << "# Written by: " << m.command << "\n"
      << "# Runs read the [material] table: [matrix] file = \"<this file>\" (or [fibre]).\n"
      << "# The [calibration] tables record how the values were obtained; nothing reads them.\n\n"
      << "[material]\n"
      << "density = " << format_number(s.matrix.density) << "\n"
      << "beam_modulus = " << format_number(r.beam_modulus) << "\n"
      << "beam_radius_ratio = " << format_number(r.radius_ratio) << "\n"
      << "strength = " << format_number(r.strength) << "\n"
      << "youngs_modulus = " << format_number(c.youngs_modulus) << "\n\n"
      << "[calibration]\n"
      << "name = " << quote_string(m.name) << "\n"
      << "ok = " << (r.ok ? "true" : "false") << "\n";
    if (!r.ok)
        o << "failure = " << quote_string(r.failure) << "\n";
    o << "packings = " << r.packings.size() << "\n"
      << "strain_measure = " << quote_string(c.strain_measure) << "\n"
      << "curves_file = " << quote_string(m.curves_file) << "\n\n"
      << "[calibration.target]\n"
      << "youngs_modulus = " << format_number(c.youngs_modulus) << "\n"
      << "poisson_ratio = " << format_number(c.poisson_ratio) << "\n"
      << "tensile_strength = " << format_number(c.tensile_strength) << "\n\n"
      << "# mean and sample standard deviation over the calibration packings\n"
      << "[calibration.achieved]\n"
      << "youngs_modulus = " << toml_stat(r.youngs_modulus) << "\n"
      << "poisson_ratio = " << toml_stat(r.poisson_ratio) << "\n"
      << "youngs_modulus_affine = " << toml_stat(r.youngs_modulus_affine) << "\n"
      << "poisson_ratio_affine = " << toml_stat(r.poisson_ratio_affine) << "\n"
      << "tensile_strength = " << toml_stat(r.tensile_strength) << "\n\n"
      << "# the packings calibrated on: their settings and realised statistics\n"
      << "[calibration.packing]\n"
      << "disks_target = " << s.packing.disks << "\n"
      << "radius_cov_target = " << format_number(s.packing.radius_cov) << "\n"
      << "target_compacity = " << format_number(s.packing.target_compacity) << "\n"
      << "target_coordination = " << format_number(s.bonding.target_coordination) << "\n"
      << "seeds = [";
    for (std::size_t k = 0; k < r.packings.size(); ++k)
        o << (k ? ", " : "") << r.packings[k].seed;
    o << "]\n"
      << "disks = " << toml_stat(disks_stat(r)) << "\n"
      << "compacity = " << toml_stat(quality_stat(r, &SpecimenQuality::compacity)) << "\n"
      << "coordination = " << toml_stat(quality_stat(r, &SpecimenQuality::coordination_mean))
      << "\n"
      << "radius_cov = " << toml_stat(quality_stat(r, &SpecimenQuality::radius_cov)) << "\n"
      << "fabric_anisotropy = " << toml_stat(quality_stat(r, &SpecimenQuality::fabric_anisotropy))
      << "\n";
    return o.str();
}

std::string material_json(const MaterialRecord& m) {
    const CalibrationResult& r = *m.result;
    const CalibrationSettings& c = m.settings->calibration;
    std::ostringstream o;
    o << "{\"name\": " << quote_string(m.name) << ", \"ok\": " << (r.ok ? "true" : "false")
      << ", \"failure\": " << quote_string(r.failure)
      << ", \"density\": " << json_number(m.settings->matrix.density)
      << ", \"beam_modulus\": " << json_number(r.beam_modulus)
      << ", \"beam_radius_ratio\": " << json_number(r.radius_ratio)
      << ", \"strength\": " << json_number(r.strength) << ", \"packings\": " << r.packings.size()
      << ", \"seconds\": " << json_number(m.seconds)
      << ", \"target\": {\"youngs_modulus\": " << json_number(c.youngs_modulus)
      << ", \"poisson_ratio\": " << json_number(c.poisson_ratio)
      << ", \"tensile_strength\": " << json_number(c.tensile_strength) << "}"
      << ", \"achieved\": {\"youngs_modulus\": " << json_stat(r.youngs_modulus)
      << ", \"poisson_ratio\": " << json_stat(r.poisson_ratio)
      << ", \"youngs_modulus_affine\": " << json_stat(r.youngs_modulus_affine)
      << ", \"poisson_ratio_affine\": " << json_stat(r.poisson_ratio_affine)
      << ", \"tensile_strength\": " << json_stat(r.tensile_strength) << "}"
      << ", \"curves_file\": " << quote_string(m.curves_file) << "}";
    return o.str();
}

} // namespace cdem::config
