#include "feasibility.hpp"

#include "geometry.hpp"
#include "packing.hpp"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace cdem {

std::string quasi_static_refusal(const RunSettings& s) {
    if (s.loading.solver != "quasi-static")
        return {};
    if (s.loading.protocol != "failure")
        return "loading.solver = \"quasi-static\" with loading.protocol = \"" + s.loading.protocol +
               "\": the quasi-static solver runs failure runs, one linear solve per failure "
               "event; accepted: loading.protocol = \"failure\", or loading.solver = "
               "\"dynamic\" or \"static\" for elastic runs";
    if (s.test_case.kind == "indentation")
        return "loading.solver = \"quasi-static\" with case.kind = \"indentation\": the "
               "indenter is a moving contact whose set of loaded disks changes as it goes in, "
               "which a sequence of linear solves at imposed displacements cannot represent; "
               "accepted: case.kind = \"tension\" or \"bending\", or loading.solver = "
               "\"dynamic\" for indentation";
    return {};
}

namespace {

std::string num(double v) {
    char buf[32];
    const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 6);
    return std::string(buf, end);
}

// The radii are R̄ (1 + σ z), z a standard normal truncated at ±truncation (core/packing.cpp).
double radius_sigma(const PackingSettings& p) {
    return p.correct_cov ? p.radius_cov / truncated_normal_std_ratio(p.truncation) : p.radius_cov;
}

bool packed(const RunSettings& s) {
    return s.specimen.kind == "packing";
}

void check_packing(const RunSettings& s, std::vector<std::string>& out) {
    const PackingSettings& p = s.packing;
    const double sigma = radius_sigma(p);
    if (1.0 - p.truncation * sigma <= 0.0)
        out.push_back("packing.radius_cov = " + num(p.radius_cov) + " truncated at " +
                      "packing.truncation = " + num(p.truncation) +
                      " standard deviations (correct_cov = " + (p.correct_cov ? "true" : "false") +
                      ") allows radii <= 0: radius_cov * truncation must stay below 1 (here " +
                      num(sigma * p.truncation) + ")");
    if (p.target_compacity > random_jamming_bound && p.radius_cov >= monodisperse_cov)
        out.push_back("packing.target_compacity = " + num(p.target_compacity) +
                      " is not reachable by a random packing of disks with radius_cov = " +
                      num(p.radius_cov) + ": they jam below " + num(random_jamming_bound) +
                      " (0.84 for radius_cov 0.3), and the packing would stop there, looser "
                      "than asked; accepted: target_compacity <= " +
                      num(random_jamming_bound) + " (up to 0.9069 only for radius_cov < " +
                      num(monodisperse_cov) + ")");
}

void check_hole(const RunSettings& s, const Box& box, std::vector<std::string>& out) {
    if (!(s.hole.radius_ratio > 0.0))
        return;
    const double diameter = 2.0 * expected_mean_radius(s);
    const double a = s.hole.radius_ratio * box.width();
    const std::string hole = "hole.radius_ratio = " + num(s.hole.radius_ratio) + " (radius " +
                             num(a / diameter) + " mean disk diameters in a specimen of " +
                             num(box.width() / diameter) + " x " + num(box.height() / diameter) +
                             ")";
    if (a < diameter) {
        out.push_back(hole +
                      " is smaller than one disk: it would remove at most a disk or two; "
                      "accepted: radius_ratio >= " +
                      num(diameter / box.width()) +
                      " for this specimen (MODEL.md §8 asks for at least 10 diameters)");
        return;
    }
    const double ligament = min_ligament_diameters * diameter;
    const double cx = s.hole.x * box.width(), cy = s.hole.y * box.height();
    const double left = cx - a, right = box.width() - cx - a;
    const double bottom = cy - a, top = box.height() - cy - a;
    const double least = std::min({left, right, bottom, top});
    if (least < ligament)
        out.push_back(hole + " at hole.x = " + num(s.hole.x) + ", hole.y = " + num(s.hole.y) +
                      " leaves " + num(least / diameter) +
                      " mean diameters of material to the nearest edge; the specimen is too "
                      "small for the hole: at least " +
                      num(min_ligament_diameters) +
                      " are needed. Lower radius_ratio, centre the hole or use more disks");
}

void check_fibres(const RunSettings& s, const Box& box, std::vector<std::string>& out) {
    if (s.fibres.arrangement == "none")
        return;
    const double mean_radius = expected_mean_radius(s);
    const FibreLayoutSettings layout = fibre_layout_settings(s.fibres, mean_radius);
    try {
        check_layout_feasible(layout, box);
    } catch (const std::exception& e) {
        out.push_back("fibres.arrangement = \"" + s.fibres.arrangement +
                      "\" with fibres.radius = " + num(s.fibres.radius) +
                      " mean disk radii in a specimen of " + num(box.width() / mean_radius) +
                      " x " + num(box.height() / mean_radius) + " mean radii (" +
                      std::to_string(expected_disks(s)) + " disks): " + e.what());
    }
}

void check_solver(const RunSettings& s, std::vector<std::string>& out) {
    if (std::string why = quasi_static_refusal(s); !why.empty())
        out.push_back(std::move(why));
}

} // namespace

std::int64_t expected_disks(const RunSettings& s) {
    if (packed(s))
        return s.packing.disks;
    // Even rows hold `columns` disks, odd rows one fewer (core/lattice.hpp).
    const std::int64_t odd_rows = s.specimen.rows / 2;
    return s.specimen.rows * s.specimen.columns - odd_rows;
}

double expected_mean_radius(const RunSettings& s) {
    return packed(s) ? s.packing.mean_radius : s.specimen.disk_radius;
}

Box expected_box(const RunSettings& s) {
    if (!packed(s)) {
        // As core/specimen.cpp builds it.
        const double R = s.specimen.disk_radius;
        return {0.0, 0.0, 2.0 * R * static_cast<double>(s.specimen.columns),
                R * (2.0 + std::sqrt(3.0) * static_cast<double>(s.specimen.rows - 1))};
    }
    const PackingSettings& p = s.packing;
    const double sigma = radius_sigma(p) * truncated_normal_std_ratio(p.truncation);
    const double disk_area = static_cast<double>(p.disks) * std::numbers::pi * p.mean_radius *
                             p.mean_radius * (1.0 + sigma * sigma);
    const double area = disk_area / p.target_compacity;
    const double width = std::sqrt(area * p.aspect_ratio);
    return {0.0, 0.0, width, area / width};
}

std::vector<std::string> infeasible_requests(const RunSettings& s) {
    std::vector<std::string> out;
    check_solver(s, out);
    if (s.specimen.kind == "file")
        return out; // the packing file decides; it is checked when read
    if (packed(s))
        check_packing(s, out);
    if (!out.empty())
        return out; // the box below needs valid radii
    const Box box = expected_box(s);
    check_hole(s, box, out);
    check_fibres(s, box, out);
    return out;
}

double memory_estimate_bytes(const RunSettings& s) {
    return memory_base_bytes + memory_bytes_per_disk * static_cast<double>(expected_disks(s));
}

double machine_memory_bytes() {
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
    double bytes = pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page)
                                         : std::numeric_limits<double>::infinity();
    // A container's limit (cgroup v2), "max" when there is none.
    std::ifstream limit("/sys/fs/cgroup/memory.max");
    std::string text;
    if (limit >> text && text != "max") {
        double v = 0.0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (ec == std::errc{} && v > 0.0)
            bytes = std::min(bytes, v);
    }
    return bytes;
}

} // namespace cdem
