#include "study_file.hpp"

#include "fracture_file.hpp"
#include "h5.hpp"
#include "layout.hpp"
#include "packing_file.hpp"
#include "particles_h5.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <optional>

namespace cdem::io {

namespace {

using h5::Handle;

void write_stamp(hid_t file, const RecordStamp& s) {
    const Handle g = h5::create_group(file, layout::study_record);
    h5::attribute(g.id(), "study_hash", s.study_hash);
    h5::attribute(g.id(), "case", s.case_name);
    h5::attribute(g.id(), "variant", s.variant);
    h5::attribute(g.id(), "realisation", s.realisation);
    h5::attribute(g.id(), "packing_seed", s.packing_seed);
    h5::attribute(g.id(), "fibre_seed", s.fibre_seed);
    h5::attribute(g.id(), "status", s.status);
    h5::attribute(g.id(), "message", s.message);
    {
        const Handle t = h5::create_group(file, layout::study_record_timing);
        h5::attribute(t.id(), layout::study_run_time, s.run_time);
        h5::attribute(t.id(), layout::study_host, s.host);
    }
    // Last: a stamp without it was cut short (the atomic write makes that unlikely, not
    // impossible when a file is copied by hand).
    h5::attribute(g.id(), layout::record_complete, std::int64_t{1});
}

RecordStamp read_stamp(hid_t file) {
    const Handle g = h5::open_group(file, layout::study_record);
    RecordStamp s;
    s.study_hash = h5::read_string_attribute(g.id(), "study_hash");
    s.case_name = h5::read_string_attribute(g.id(), "case");
    s.variant = h5::read_string_attribute(g.id(), "variant");
    s.realisation = h5::read_int_attribute(g.id(), "realisation");
    s.packing_seed = h5::read_int_attribute(g.id(), "packing_seed");
    s.fibre_seed = h5::read_int_attribute(g.id(), "fibre_seed");
    s.status = h5::read_string_attribute(g.id(), "status");
    s.message = h5::read_string_attribute(g.id(), "message");
    const Handle t = h5::open_group(file, layout::study_record_timing);
    s.run_time = h5::read_double_attribute(t.id(), layout::study_run_time);
    s.host = h5::read_string_attribute(t.id(), layout::study_host);
    return s;
}

constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();

// A column of the table: doubles, integers or strings, a row per realisation.
struct Column {
    H5T_class_t kind = H5T_FLOAT;
    std::vector<double> reals;
    std::vector<std::int64_t> integers;
    std::vector<std::string> texts;

    void resize(std::size_t rows) {
        reals.resize(kind == H5T_FLOAT ? rows : 0, not_a_number);
        integers.resize(kind == H5T_INTEGER ? rows : 0, -1);
        texts.resize(kind == H5T_STRING ? rows : 0);
    }
    void write(hid_t parent, const std::string& name) const {
        if (kind == H5T_FLOAT)
            h5::write(parent, name, reals, {reals.size()});
        else if (kind == H5T_INTEGER)
            h5::write(parent, name, integers, {integers.size()});
        else
            h5::write(parent, name, texts);
    }
};

// Ragged arrays: every dataset of a record's group, one record after another, with offsets.
struct Ragged {
    std::map<std::string, Column> columns; // by name: datasets [row] or [row, width]
    std::map<std::string, hsize_t> width;  // 1 for [row] datasets
    std::vector<std::int64_t> offsets{0};
    std::vector<std::string> kind_names; // /events' attribute, copied

    // Appends the datasets of `group` (all of the same row count) of one record; none when the
    // record has no such group.
    void append(hid_t file, const std::string& group) {
        std::int64_t rows = 0;
        if (h5::exists(file, group)) {
            const Handle g = h5::open_group(file, group);
            for (const std::string& name : h5::link_names(g.id())) {
                const auto shape = h5::shape_of(g.id(), name);
                if (shape.empty())
                    continue;
                const H5T_class_t kind = h5::dataset_class(g.id(), name);
                Column& c = columns[name];
                if (c.reals.empty() && c.integers.empty())
                    c.kind = kind == H5T_INTEGER ? H5T_INTEGER : H5T_FLOAT;
                width[name] = shape.size() > 1 ? shape[1] : 1;
                rows = static_cast<std::int64_t>(shape[0]);
                if (c.kind == H5T_INTEGER) {
                    const auto v = h5::read_int64s(g.id(), name);
                    c.integers.insert(c.integers.end(), v.begin(), v.end());
                } else {
                    const auto v = h5::read_doubles(g.id(), name);
                    c.reals.insert(c.reals.end(), v.begin(), v.end());
                }
            }
            if (kind_names.empty() && H5Aexists(g.id(), "kind_names") > 0)
                kind_names = h5::read_string_array_attribute(g.id(), "kind_names");
        }
        offsets.push_back(offsets.back() + rows);
    }
    void append_points(const std::vector<double>& xy) {
        Column& c = columns[layout::study_points];
        width[layout::study_points] = 2;
        c.reals.insert(c.reals.end(), xy.begin(), xy.end());
        offsets.push_back(offsets.back() + static_cast<std::int64_t>(xy.size() / 2));
    }
    void write(hid_t parent, const std::string& name) const {
        const Handle g = h5::create_group(parent, name);
        for (const auto& [column, c] : columns) {
            const hsize_t w = width.at(column);
            const hsize_t n = (c.kind == H5T_INTEGER ? c.integers.size() : c.reals.size()) / w;
            if (c.kind == H5T_INTEGER)
                h5::write(g.id(), column, c.integers,
                          w == 1 ? std::vector<hsize_t>{n} : std::vector<hsize_t>{n, w});
            else
                h5::write(g.id(), column, c.reals,
                          w == 1 ? std::vector<hsize_t>{n} : std::vector<hsize_t>{n, w});
        }
        if (name == layout::study_main_crack || name == layout::study_failed_disks)
            if (columns.empty())
                h5::write(g.id(), layout::study_points, std::vector<double>{}, {0, 2});
        h5::write(g.id(), layout::study_offsets, offsets, {offsets.size()});
        if (!kind_names.empty())
            h5::attribute(g.id(), "kind_names", kind_names);
    }
};

// The final positions [disk, 2] of the disks RDEF failed (the last H5MD frame).
std::vector<double> failed_positions(hid_t file) {
    const std::string base = layout::particles;
    const std::string position = base + '/' + layout::position + "/value";
    const std::string failed = base + '/' + layout::failed + "/value";
    if (!h5::exists(file, position) || !h5::exists(file, failed))
        return {};
    const auto shape = h5::shape_of(file, failed); // [frame, particle]
    const auto x = h5::read_doubles(file, position);
    const auto f = h5::read_doubles(file, failed);
    const std::size_t frames = shape[0], n = shape[1], last = (frames - 1) * n;
    std::vector<double> out;
    for (std::size_t k = 0; k < n; ++k)
        if (f[last + k] != 0.0) {
            out.push_back(x[2 * (last + k)]);
            out.push_back(x[2 * (last + k) + 1]);
        }
    return out;
}

std::vector<double> main_crack_path(hid_t file) {
    const std::string path = std::string(layout::cracks) + '/' + layout::crack_main_path;
    if (!h5::exists(file, path))
        return {};
    return h5::read_doubles(file, path);
}

} // namespace

void write_record(const std::filesystem::path& path, const std::string& resolved_toml,
                  const FractureResult& result, const RecordStamp& stamp) {
    write_fracture_file(path, resolved_toml, result, [&](hid_t file) { write_stamp(file, stamp); });
}

void write_failed_record(const std::filesystem::path& path, const std::string& resolved_toml,
                         const RecordStamp& stamp) {
    write_atomically(
        path,
        [&](hid_t file) {
            write_header(file, layout::record_schema, resolved_toml);
            write_stamp(file, stamp);
        },
        [] {});
}

RecordCheck check_record(const std::filesystem::path& path, const std::string& study_hash,
                         const std::string& case_name, const std::string& variant,
                         std::int64_t realisation) {
    std::error_code error;
    if (!std::filesystem::is_regular_file(path, error))
        return {false, "missing"};
    if (H5Fis_hdf5(path.c_str()) <= 0)
        return {false, "not an HDF5 file"};
    try {
        const Handle file = h5::open_file_read(path.string());
        if (!h5::exists(file.id(), layout::study_record))
            return {false, "no " + std::string(layout::study_record) + " stamp"};
        const Handle g = h5::open_group(file.id(), layout::study_record);
        if (H5Aexists(g.id(), layout::record_complete) <= 0)
            return {false, "an incomplete stamp"};
        const RecordStamp s = read_stamp(file.id());
        if (s.study_hash != study_hash)
            return {false, "a record of another study (hash " + s.study_hash + ")"};
        if (s.case_name != case_name || s.variant != variant || s.realisation != realisation)
            return {false, "the record of " + s.case_name + "/" + s.variant + " realisation " +
                               std::to_string(s.realisation)};
        // A run's record must read back whole: its summary and curve (checksummed datasets).
        if (H5Aexists(file.id(), layout::schema_attribute) <= 0)
            return {false, "no schema attribute"};
        if (h5::read_string_attribute(file.id(), layout::schema_attribute) == layout::run_schema) {
            if (!h5::exists(file.id(), layout::summary) || !h5::exists(file.id(), layout::curve))
                return {false, "no summary or curve"};
            const Handle curve = h5::open_group(file.id(), layout::curve);
            for (const std::string& name : h5::link_names(curve.id()))
                (void)h5::read_doubles(curve.id(), name);
        }
    } catch (const std::exception& e) {
        return {false, std::string("unreadable: ") + e.what()};
    }
    return {true, ""};
}

RecordStamp read_record_stamp(const std::filesystem::path& path) {
    try {
        const Handle file = h5::open_file_read(path.string());
        return read_stamp(file.id());
    } catch (const std::exception& e) {
        throw FileError(path.string() + ": not a study record (" + e.what() + ")");
    }
}

std::int64_t write_study_file(const std::filesystem::path& study_dir,
                              const std::vector<StudyCell>& cells, const std::string& study_hash,
                              const std::vector<std::pair<std::string, std::string>>& provenance) {
    std::int64_t merged = 0;
    write_atomically(
        study_dir / "study.h5",
        [&](hid_t out) {
            h5::attribute(out, layout::schema_attribute, std::string(layout::study_schema));
            h5::attribute(out, layout::schema_version_attribute,
                          std::int64_t{layout::schema_version});
            {
                const Handle p = h5::create_group(out, layout::study_provenance);
                for (const auto& [key, value] : provenance)
                    h5::attribute(p.id(), key, value);
            }
            for (const StudyCell& cell : cells) {
                const std::size_t rows = cell.records.size();
                const Handle g = h5::create_group(out, std::string(layout::study_cells) + '/' +
                                                           cell.case_name + '/' + cell.variant);
                h5::attribute(g.id(), "case", cell.case_name);
                h5::attribute(g.id(), "variant", cell.variant);
                h5::attribute(g.id(), "config", cell.config_toml);
                h5::attribute(g.id(), "realisations", static_cast<std::int64_t>(rows));
                // The fixed columns, then the records' /summary attributes by name.
                std::vector<std::string> order{"realisation", "packing_seed", "fibre_seed",
                                               "status",      "message",      "record",
                                               "run_time",    "host"};
                std::map<std::string, Column> table;
                auto fixed = [&](const std::string& name, H5T_class_t kind) {
                    table[name].kind = kind;
                    table[name].resize(rows);
                };
                fixed("realisation", H5T_INTEGER);
                fixed("packing_seed", H5T_INTEGER);
                fixed("fibre_seed", H5T_INTEGER);
                for (const char* s : {"status", "message", "record", "host"})
                    fixed(s, H5T_STRING);
                fixed("run_time", H5T_FLOAT);
                std::vector<std::string> summary_order;
                Ragged curves, events, crack_paths, failed;
                bool box_written = false;
                for (std::size_t r = 0; r < rows; ++r) {
                    table["realisation"].integers[r] = static_cast<std::int64_t>(r);
                    table["packing_seed"].integers[r] = cell.packing_seeds[r];
                    table["fibre_seed"].integers[r] = cell.fibre_seeds[r];
                    table["record"].texts[r] = cell.records[r];
                    const std::filesystem::path path = study_dir / cell.records[r];
                    const RecordCheck check =
                        check_record(path, study_hash, cell.case_name, cell.variant,
                                     static_cast<std::int64_t>(r));
                    if (!check.valid) {
                        table["status"].texts[r] = "missing";
                        table["message"].texts[r] = check.reason;
                        for (Ragged* ragged : {&curves, &events, &crack_paths, &failed})
                            ragged->offsets.push_back(ragged->offsets.back());
                        continue;
                    }
                    ++merged;
                    const Handle file = h5::open_file_read(path.string());
                    const RecordStamp s = read_stamp(file.id());
                    table["status"].texts[r] = s.status;
                    table["message"].texts[r] = s.message;
                    table["run_time"].reals[r] = s.run_time;
                    table["host"].texts[r] = s.host;
                    if (h5::exists(file.id(), layout::summary)) {
                        const Handle summary = h5::open_group(file.id(), layout::summary);
                        for (const std::string& name : h5::attribute_names(summary.id())) {
                            if (name == "status" || name == "message")
                                continue; // the stamp's, which covers every realisation
                            auto [it, fresh] = table.try_emplace(name);
                            Column& c = it->second;
                            if (fresh) {
                                const H5T_class_t kind = h5::attribute_class(summary.id(), name);
                                c.kind =
                                    kind == H5T_STRING || kind == H5T_INTEGER ? kind : H5T_FLOAT;
                                c.resize(rows);
                                summary_order.push_back(name);
                            }
                            if (c.kind == H5T_STRING)
                                c.texts[r] = h5::read_string_attribute(summary.id(), name);
                            else if (c.kind == H5T_INTEGER)
                                c.integers[r] = h5::read_int_attribute(summary.id(), name);
                            else
                                c.reals[r] = h5::read_double_attribute(summary.id(), name);
                        }
                    }
                    curves.append(file.id(), layout::curve);
                    events.append(file.id(), layout::events);
                    crack_paths.append_points(main_crack_path(file.id()));
                    failed.append_points(failed_positions(file.id()));
                    const std::string edges = std::string(layout::particles_box) + "/edges";
                    if (!box_written && h5::exists(file.id(), edges)) {
                        // the specimen's extent, [0, width] x [0, height]: the frame of the
                        // cell's maps (the first run record's; a cell's specimens share it)
                        const auto box = h5::read_doubles(file.id(), edges);
                        h5::attribute(g.id(), layout::study_box_width, box.at(0));
                        h5::attribute(g.id(), layout::study_box_height, box.at(1));
                        box_written = true;
                    }
                }
                std::sort(summary_order.begin(), summary_order.end());
                order.insert(order.end(), summary_order.begin(), summary_order.end());
                const Handle t = h5::create_group(g.id(), layout::study_table);
                for (const std::string& name : order)
                    table.at(name).write(t.id(), name);
                h5::attribute(t.id(), layout::study_columns, order);
                curves.write(g.id(), layout::study_curves);
                events.write(g.id(), layout::study_events);
                crack_paths.write(g.id(), layout::study_main_crack);
                failed.write(g.id(), layout::study_failed_disks);
            }
        },
        [] {});
    return merged;
}

} // namespace cdem::io
