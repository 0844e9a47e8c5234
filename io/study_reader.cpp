#include "study_reader.hpp"

#include "h5.hpp"
#include "layout.hpp"
#include "packing_file.hpp" // FileError
#include "particles_h5.hpp" // write_atomically

#include <string>
#include <vector>

namespace cdem::io {

using h5::Handle;

namespace {

// Every dataset of a ragged group as doubles, its offsets as integers; none when absent (a
// study file of an older collect).
RaggedColumns read_ragged(hid_t cell, const std::string& name, std::size_t rows,
                          const std::string& where) {
    RaggedColumns r;
    if (!h5::exists(cell, name)) {
        r.offsets.assign(rows + 1, 0);
        return r;
    }
    const Handle g = h5::open_group(cell, name);
    r.offsets = h5::read_int64s(g.id(), layout::study_offsets);
    if (r.offsets.size() != rows + 1)
        throw FileError(where + "/" + name + "/offsets has " + std::to_string(r.offsets.size()) +
                        " entries, the table " + std::to_string(rows) + " rows (+1 expected)");
    for (const std::string& column : h5::link_names(g.id())) {
        if (column == layout::study_offsets)
            continue;
        r.columns[column] = h5::read_doubles(g.id(), column);
        const auto shape = h5::shape_of(g.id(), column);
        const auto entries = shape.empty() ? 0 : static_cast<std::int64_t>(shape[0]);
        if (entries != r.offsets.back())
            throw FileError(where + "/" + name + "/" + column + " has " + std::to_string(entries) +
                            " rows, its offsets end at " + std::to_string(r.offsets.back()));
    }
    return r;
}

// A precision study's attributes of a cell; their arrays one entry per quantity.
CellPrecision read_precision(hid_t cell, const std::string& where) {
    CellPrecision p;
    p.stopped = h5::read_string_attribute(cell, layout::study_precision_stopped);
    p.rounds = h5::read_int_attribute(cell, layout::study_precision_rounds);
    p.quantities = h5::read_string_array_attribute(cell, layout::study_precision_quantities);
    p.n = h5::read_int_array_attribute(cell, layout::study_precision_n);
    p.reached = h5::read_int_array_attribute(cell, layout::study_precision_reached);
    p.estimate = h5::read_double_array_attribute(cell, layout::study_precision_estimate);
    p.half_width = h5::read_double_array_attribute(cell, layout::study_precision_half_width);
    p.target = h5::read_double_array_attribute(cell, layout::study_precision_target);
    const std::size_t q = p.quantities.size();
    if (p.n.size() != q || p.reached.size() != q || p.estimate.size() != q ||
        p.half_width.size() != q || p.target.size() != q)
        throw FileError(where + ": its precision_* attributes disagree in length (" +
                        std::to_string(q) + " quantities)");
    return p;
}

StudyCellData read_cell(hid_t file, const std::string& case_name, const std::string& variant) {
    const std::string where = std::string(layout::study_cells) + '/' + case_name + '/' + variant;
    const Handle g = h5::open_group(file, where);
    StudyCellData c;
    c.case_name = case_name;
    c.variant = variant;
    if (H5Aexists(g.id(), "config") > 0)
        c.config_toml = h5::read_string_attribute(g.id(), "config");
    if (H5Aexists(g.id(), layout::study_box_width) > 0) {
        c.box_width = h5::read_double_attribute(g.id(), layout::study_box_width);
        c.box_height = h5::read_double_attribute(g.id(), layout::study_box_height);
    }
    if (H5Aexists(g.id(), layout::study_cross_check_of) > 0) {
        c.cross_check_of = h5::read_string_attribute(g.id(), layout::study_cross_check_of);
        c.cross_check_name = h5::read_string_attribute(g.id(), layout::study_cross_check_name);
    }
    if (H5Aexists(g.id(), layout::study_precision_stopped) > 0)
        c.precision = read_precision(g.id(), where);
    if (!h5::exists(g.id(), layout::study_table))
        throw FileError(where + " has no " + layout::study_table + " table");
    const Handle t = h5::open_group(g.id(), layout::study_table);
    c.column_order = h5::read_string_array_attribute(t.id(), layout::study_columns);
    bool first = true;
    for (const std::string& name : c.column_order) {
        if (!h5::exists(t.id(), name))
            throw FileError(where + "/" + layout::study_table + " lists column " + name +
                            " but has no such dataset");
        const H5T_class_t kind = h5::dataset_class(t.id(), name);
        std::size_t rows = 0;
        if (kind == H5T_STRING) {
            auto v = h5::read_strings(t.id(), name);
            rows = v.size();
            c.texts[name] = std::move(v);
        } else if (kind == H5T_INTEGER) {
            const auto v = h5::read_int64s(t.id(), name);
            rows = v.size();
            c.numbers[name] = std::vector<double>(v.begin(), v.end());
        } else {
            auto v = h5::read_doubles(t.id(), name);
            rows = v.size();
            c.numbers[name] = std::move(v);
        }
        if (first)
            c.realisations = rows;
        else if (rows != c.realisations)
            throw FileError(where + "/" + layout::study_table + "/" + name + " has " +
                            std::to_string(rows) + " rows, the first column " +
                            std::to_string(c.realisations));
        first = false;
    }
    if (!c.texts.contains("status"))
        throw FileError(where + "/" + layout::study_table + " has no status column");
    c.curves = read_ragged(g.id(), layout::study_curves, c.realisations, where);
    c.main_crack = read_ragged(g.id(), layout::study_main_crack, c.realisations, where);
    c.failed = read_ragged(g.id(), layout::study_failed_disks, c.realisations, where);
    return c;
}

} // namespace

std::string StudyData::provenance_value(const std::string& key) const {
    for (const auto& [k, v] : provenance)
        if (k == key)
            return v;
    return "";
}

std::filesystem::path study_file_of(const std::filesystem::path& path) {
    if (std::filesystem::is_directory(path)) {
        const auto file = path / "study.h5";
        if (!std::filesystem::exists(file))
            throw FileError(path.string() + ": no study.h5 in this folder (run `cdem study` into " +
                            "it, or `cdem collect " + path.string() + "` to merge its records)");
        return file;
    }
    if (!std::filesystem::exists(path))
        throw FileError(path.string() + ": no such file or folder");
    return path;
}

StudyData read_study_data(const std::filesystem::path& path) {
    const std::filesystem::path file_path = study_file_of(path);
    const std::string name = file_path.string();
    h5::quiet_errors();
    if (H5Fis_hdf5(name.c_str()) <= 0)
        throw FileError(name + ": not an HDF5 file");
    StudyData d;
    d.file = file_path;
    try {
        const Handle file = h5::open_file_read(name);
        if (H5Aexists(file.id(), layout::schema_attribute) <= 0 ||
            h5::read_string_attribute(file.id(), layout::schema_attribute) != layout::study_schema)
            throw FileError(name + ": not a study file (attribute " + layout::schema_attribute +
                            " is not \"" + layout::study_schema + "\")");
        const std::int64_t version =
            h5::read_int_attribute(file.id(), layout::schema_version_attribute);
        if (version != layout::schema_version)
            throw FileError(name + ": study file of schema version " + std::to_string(version) +
                            "; this cdem reads version " + std::to_string(layout::schema_version));
        if (h5::exists(file.id(), layout::study_provenance)) {
            const Handle p = h5::open_group(file.id(), layout::study_provenance);
            for (const std::string& key : h5::attribute_names(p.id()))
                if (h5::attribute_class(p.id(), key) == H5T_STRING)
                    d.provenance.emplace_back(key, h5::read_string_attribute(p.id(), key));
        }
        if (!h5::exists(file.id(), layout::study_cells))
            throw FileError(name + ": no " + std::string(layout::study_cells) + " group");
        const Handle cells = h5::open_group(file.id(), layout::study_cells);
        for (const std::string& case_name : h5::link_names(cells.id())) {
            const Handle c = h5::open_group(cells.id(), case_name);
            for (const std::string& variant : h5::link_names(c.id()))
                d.cells.push_back(read_cell(file.id(), case_name, variant));
        }
    } catch (const FileError& e) {
        const std::string what = e.what();
        throw FileError(what.starts_with(name) ? what : name + ": " + what);
    } catch (const std::exception& e) {
        throw FileError(name + ": unreadable study file, truncated or damaged (" + e.what() + ")");
    }
    return d;
}

void write_study_stats(const std::filesystem::path& study_file, const std::string& json,
                       const std::vector<CellStatsArrays>& cells) {
    const std::string name = study_file.string();
    // A fresh copy of everything but /stats (deleting a group would leave its space unused in
    // the file, growing it with every run), then the new /stats.
    write_atomically(
        study_file,
        [&](hid_t out) {
            const Handle in = h5::open_file_read(name);
            h5::attribute(out, layout::schema_attribute, std::string(layout::study_schema));
            h5::attribute(out, layout::schema_version_attribute,
                          std::int64_t{layout::schema_version});
            for (const std::string& link : h5::link_names(in.id())) {
                if ('/' + link == layout::study_stats)
                    continue;
                if (H5Ocopy(in.id(), link.c_str(), out, link.c_str(), H5P_DEFAULT, H5P_DEFAULT) < 0)
                    throw h5::H5Error("HDF5: cannot copy /" + link + " of " + name);
            }
            const Handle stats = h5::create_group(out, layout::study_stats);
            h5::attribute(stats.id(), layout::stats_json, json);
            for (const CellStatsArrays& c : cells) {
                const Handle g = h5::create_group(stats.id(), std::string("cells/") + c.case_name +
                                                                  '/' + c.variant);
                {
                    const Handle m = h5::create_group(g.id(), layout::stats_damage_map);
                    h5::write(m.id(), layout::stats_probability, c.damage_probability,
                              {c.map_rows, c.map_columns});
                    std::vector<double> xs(c.map_columns + 1), ys(c.map_rows + 1);
                    for (std::size_t k = 0; k < xs.size(); ++k)
                        xs[k] = c.map_x0 + static_cast<double>(k) * c.map_cell;
                    for (std::size_t k = 0; k < ys.size(); ++k)
                        ys[k] = c.map_y0 + static_cast<double>(k) * c.map_cell;
                    h5::write(m.id(), layout::grid_x_nodes, xs, {xs.size()});
                    h5::write(m.id(), layout::grid_y_nodes, ys, {ys.size()});
                    h5::attribute(m.id(), layout::grid_x0, c.map_x0);
                    h5::attribute(m.id(), layout::grid_y0, c.map_y0);
                    h5::attribute(m.id(), layout::grid_cell, c.map_cell);
                    h5::attribute(m.id(), "realisations", c.map_realisations);
                }
                {
                    const Handle e = h5::create_group(g.id(), layout::stats_envelope);
                    const hsize_t n = c.envelope_displacement.size();
                    h5::write(e.id(), layout::frame_displacement, c.envelope_displacement, {n});
                    h5::write(e.id(), "median", c.envelope_median, {n});
                    h5::write(e.id(), "low", c.envelope_low, {n});
                    h5::write(e.id(), "high", c.envelope_high, {n});
                    h5::write(e.id(), "count", c.envelope_count, {n});
                    h5::attribute(e.id(), "low_quantile", c.envelope_low_quantile);
                    h5::attribute(e.id(), "high_quantile", c.envelope_high_quantile);
                }
                for (const auto& q : c.convergence) {
                    const Handle k = h5::create_group(
                        g.id(), std::string(layout::stats_convergence) + '/' + q.quantity);
                    const hsize_t n = q.n.size();
                    h5::write(k.id(), "n", q.n, {n});
                    h5::write(k.id(), "mean", q.mean, {n});
                    h5::write(k.id(), "low", q.low, {n});
                    h5::write(k.id(), "high", q.high, {n});
                }
            }
        },
        [] {});
}

} // namespace cdem::io
