#include "study_file.hpp"

#include "fracture_file.hpp"
#include "h5.hpp"
#include "layout.hpp"
#include "packing_file.hpp"
#include "particles_h5.hpp"

#include <cctype>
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

// A record's dataset of /curve or /events, read whole.
struct RaggedDataset {
    std::string name;
    H5T_class_t kind = H5T_FLOAT; // H5T_INTEGER or H5T_FLOAT
    hsize_t width = 1;            // 1 for [row] datasets
    std::vector<double> reals;
    std::vector<std::int64_t> integers;
};

// A record's /curve or /events: its datasets (all of one row count).
struct RaggedPart {
    std::vector<RaggedDataset> datasets;
    std::int64_t rows = 0;
    std::vector<std::string> kind_names;
};

// A /summary attribute of a record.
struct SummaryValue {
    H5T_class_t kind = H5T_FLOAT; // H5T_STRING, H5T_INTEGER or H5T_FLOAT
    double real = not_a_number;
    std::int64_t integer = -1;
    std::string text;
};

// Everything the merge takes from a record, read (and checked) before anything is merged: a
// record that fails any read is not merged at all.
struct RecordContent {
    RecordStamp stamp;
    std::vector<std::pair<std::string, SummaryValue>> summary; // in name order
    RaggedPart curve, events;
    std::vector<double> main_crack, failed_xy; // [point, 2] flattened
    bool has_box = false;
    double box_width = 0.0, box_height = 0.0;
};

// A record found damaged: why, in a few words (thrown inside the check, caught there).
struct Damage {
    std::string reason;
};

// Runs `read`; an HDF5 failure becomes the damage "WHAT unreadable (the library's message)".
template <class F>
auto reading(const std::string& what, F&& read) {
    try {
        return read();
    } catch (const h5::H5Error& e) {
        // "HDF5: cannot read dataset value (data error detected by Fletcher32 checksum)": the
        // library's reason is what matters, the object is `what`
        const std::string message = e.what();
        const auto open = message.find(" (");
        const std::string detail = open != std::string::npos && message.ends_with(")")
                                       ? message.substr(open + 2, message.size() - open - 3)
                                       : message;
        throw Damage{what + " unreadable: " + detail};
    }
}

// Ragged arrays: every dataset of a record's group, one record after another, with offsets.
struct Ragged {
    std::map<std::string, Column> columns; // by name: datasets [row] or [row, width]
    std::map<std::string, hsize_t> width;  // 1 for [row] datasets
    std::vector<std::int64_t> offsets{0};
    std::vector<std::string> kind_names; // /events' attribute, copied

    // Whether a record's part fits the columns already there (the same widths).
    [[nodiscard]] std::string misfit(const RaggedPart& part, const std::string& group) const {
        for (const RaggedDataset& d : part.datasets)
            if (const auto w = width.find(d.name); w != width.end() && w->second != d.width)
                return "dataset " + group + "/" + d.name + " has " + std::to_string(d.width) +
                       " columns, the cell's other records " + std::to_string(w->second);
        return "";
    }
    // Appends the datasets of one record's group; none when the record has no such group.
    void append(const RaggedPart& part) {
        for (const RaggedDataset& d : part.datasets) {
            Column& c = columns[d.name];
            if (c.reals.empty() && c.integers.empty())
                c.kind = d.kind;
            width[d.name] = d.width;
            if (c.kind == H5T_INTEGER) {
                if (d.kind == H5T_INTEGER)
                    c.integers.insert(c.integers.end(), d.integers.begin(), d.integers.end());
                else
                    for (const double v : d.reals)
                        c.integers.push_back(static_cast<std::int64_t>(v));
            } else {
                if (d.kind == H5T_INTEGER)
                    for (const std::int64_t v : d.integers)
                        c.reals.push_back(static_cast<double>(v));
                else
                    c.reals.insert(c.reals.end(), d.reals.begin(), d.reals.end());
            }
        }
        if (kind_names.empty())
            kind_names = part.kind_names;
        offsets.push_back(offsets.back() + part.rows);
    }
    void append_empty() { offsets.push_back(offsets.back()); }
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

std::string shape_text(const std::vector<hsize_t>& shape) {
    std::string s = "[";
    for (std::size_t k = 0; k < shape.size(); ++k)
        s += (k ? ", " : "") + std::to_string(shape[k]);
    return s + "]";
}

// The datasets of a record's group (all of the same row count); none when it has no such group.
RaggedPart read_ragged_part(hid_t file, const std::string& group) {
    RaggedPart part;
    if (!h5::exists(file, group))
        return part;
    const Handle g = reading("group " + group, [&] { return h5::open_group(file, group); });
    const auto names = reading("group " + group, [&] { return h5::link_names(g.id()); });
    bool first = true;
    for (const std::string& name : names) {
        const std::string full = group + "/" + name;
        const auto shape = reading("dataset " + full, [&] { return h5::shape_of(g.id(), name); });
        if (shape.empty())
            continue;
        if (shape.size() > 2)
            throw Damage{"dataset " + full + " has shape " + shape_text(shape) +
                         ", expected [row] or [row, column]"};
        const auto rows = static_cast<std::int64_t>(shape[0]);
        if (!first && rows != part.rows)
            throw Damage{"dataset " + full + " has " + std::to_string(rows) + " rows, " + group +
                         "'s others " + std::to_string(part.rows)};
        first = false;
        part.rows = rows;
        RaggedDataset d;
        d.name = name;
        d.width = shape.size() > 1 ? shape[1] : 1;
        d.kind = reading("dataset " + full, [&] { return h5::dataset_class(g.id(), name); }) ==
                         H5T_INTEGER
                     ? H5T_INTEGER
                     : H5T_FLOAT;
        if (d.kind == H5T_INTEGER)
            d.integers = reading("dataset " + full, [&] { return h5::read_int64s(g.id(), name); });
        else
            d.reals = reading("dataset " + full, [&] { return h5::read_doubles(g.id(), name); });
        part.datasets.push_back(std::move(d));
    }
    if (H5Aexists(g.id(), "kind_names") > 0)
        part.kind_names = reading("attribute " + group + " kind_names", [&] {
            return h5::read_string_array_attribute(g.id(), "kind_names");
        });
    return part;
}

// The final positions [disk, 2] of the disks RDEF failed (the last H5MD frame).
std::vector<double> failed_positions(hid_t file) {
    const std::string base = layout::particles;
    const std::string position = base + '/' + layout::position + "/value";
    const std::string failed = base + '/' + layout::failed + "/value";
    if (!h5::exists(file, position) || !h5::exists(file, failed))
        return {};
    // [frame, particle] and [frame, particle, 2]
    const auto shape = reading("dataset " + failed, [&] { return h5::shape_of(file, failed); });
    const auto x_shape =
        reading("dataset " + position, [&] { return h5::shape_of(file, position); });
    if (shape.size() != 2 || shape[0] == 0)
        throw Damage{"dataset " + failed + " has shape " + shape_text(shape) +
                     ", expected [frame, particle] with a frame at least"};
    if (x_shape.size() != 3 || x_shape[0] != shape[0] || x_shape[1] != shape[1] || x_shape[2] != 2)
        throw Damage{"dataset " + position + " has shape " + shape_text(x_shape) + ", expected [" +
                     std::to_string(shape[0]) + ", " + std::to_string(shape[1]) + ", 2]"};
    const auto x = reading("dataset " + position, [&] { return h5::read_doubles(file, position); });
    const auto f = reading("dataset " + failed, [&] { return h5::read_doubles(file, failed); });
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
    auto xy = reading("dataset " + path, [&] { return h5::read_doubles(file, path); });
    if (xy.size() % 2 != 0)
        throw Damage{"dataset " + path + " has an odd number of values, expected [point, 2]"};
    return xy;
}

// Reads every dataset under `group` whole (its checksum checked), groups within included.
void read_every_dataset(hid_t group, const std::string& path) {
    const auto names =
        reading("group " + (path.empty() ? "/" : path), [&] { return h5::link_names(group); });
    for (const std::string& name : names) {
        const std::string full = path + "/" + name;
        const Handle object = reading("object " + full, [&] {
            return Handle(H5Oopen(group, name.c_str(), H5P_DEFAULT), H5Oclose, "open " + full);
        });
        const H5I_type_t type = H5Iget_type(object.id());
        if (type == H5I_GROUP)
            read_every_dataset(object.id(), full);
        else if (type == H5I_DATASET)
            reading("dataset " + full, [&] { h5::read_whole(group, name); });
    }
}

// A record's /summary attributes in name order, but status and message (the stamp's, which
// covers every realisation); none when it has no /summary (a realisation that did not run).
std::vector<std::pair<std::string, SummaryValue>> read_summary(hid_t f) {
    std::vector<std::pair<std::string, SummaryValue>> out;
    if (!h5::exists(f, layout::summary))
        return out;
    const std::string where = std::string("group ") + layout::summary;
    const Handle summary = reading(where, [&] { return h5::open_group(f, layout::summary); });
    for (const std::string& name :
         reading(where, [&] { return h5::attribute_names(summary.id()); })) {
        if (name == "status" || name == "message")
            continue;
        const std::string what = "attribute " + std::string(layout::summary) + " " + name;
        SummaryValue v;
        const H5T_class_t kind =
            reading(what, [&] { return h5::attribute_class(summary.id(), name); });
        v.kind = kind == H5T_STRING || kind == H5T_INTEGER ? kind : H5T_FLOAT;
        if (v.kind == H5T_STRING)
            v.text = reading(what, [&] { return h5::read_string_attribute(summary.id(), name); });
        else if (v.kind == H5T_INTEGER)
            v.integer = reading(what, [&] { return h5::read_int_attribute(summary.id(), name); });
        else
            v.real = reading(what, [&] { return h5::read_double_attribute(summary.id(), name); });
        out.emplace_back(name, std::move(v));
    }
    return out;
}

// "truncated file: eof = 1000, sblock->base_addr = 0, stored_eof = 4000" (HDF5's message on
// opening a file shorter than its superblock says) as "truncated: 1000 of 4000 bytes".
std::string open_failure(const std::string& message) {
    const auto eof = message.find("eof = ");
    const auto stored = message.find("stored_eof = ");
    if (message.find("truncated file") == std::string::npos || eof == std::string::npos ||
        stored == std::string::npos)
        return "truncated or damaged (" + message + ")";
    const auto number = [&](std::size_t at) {
        std::size_t end = at;
        while (end < message.size() && std::isdigit(static_cast<unsigned char>(message[end])))
            ++end;
        return message.substr(at, end - at);
    };
    return "truncated: " + number(eof + 6) + " of " + number(stored + 13) + " bytes";
}

// The check of a record (check_record), and with `content` the reading of what the merge takes.
RecordCheck inspect_record(const std::filesystem::path& path, const std::string& study_hash,
                           const std::string& case_name, const std::string& variant,
                           std::int64_t realisation, RecordContent* content) {
    std::error_code error;
    if (!std::filesystem::is_regular_file(path, error))
        return {false, "missing"};
    if (std::filesystem::file_size(path, error) == 0 && !error)
        return {false, "empty (0 bytes)"};
    h5::quiet_errors();
    if (H5Fis_hdf5(path.c_str()) <= 0)
        return {false, "not an HDF5 file"};
    try {
        Handle file;
        try {
            file = h5::open_file_read(path.string());
        } catch (const h5::H5Error& e) {
            return {false, open_failure(e.what())};
        }
        const hid_t f = file.id();
        // The schema first: a record of another version may be laid out otherwise.
        if (H5Aexists(f, layout::schema_attribute) <= 0)
            return {false, std::string("no ") + layout::schema_attribute +
                               " attribute: not a cdem record"};
        const std::string schema =
            reading(std::string("attribute ") + layout::schema_attribute,
                    [&] { return h5::read_string_attribute(f, layout::schema_attribute); });
        if (schema != layout::run_schema && schema != layout::record_schema)
            return {false, "a \"" + schema + "\" file, not a study record"};
        if (H5Aexists(f, layout::schema_version_attribute) <= 0)
            return {false, std::string("no ") + layout::schema_version_attribute + " attribute"};
        const std::int64_t version =
            reading(std::string("attribute ") + layout::schema_version_attribute,
                    [&] { return h5::read_int_attribute(f, layout::schema_version_attribute); });
        if (version != layout::schema_version)
            return {false, "schema version " + std::to_string(version) + ", expected " +
                               std::to_string(layout::schema_version)};
        if (!h5::exists(f, layout::study_record))
            return {false, "no " + std::string(layout::study_record) + " stamp"};
        {
            const Handle g = reading(std::string("group ") + layout::study_record,
                                     [&] { return h5::open_group(f, layout::study_record); });
            if (H5Aexists(g.id(), layout::record_complete) <= 0)
                return {false, "an incomplete stamp (no " + std::string(layout::record_complete) +
                                   " attribute)"};
        }
        const RecordStamp s =
            reading(std::string("stamp ") + layout::study_record, [&] { return read_stamp(f); });
        if (s.study_hash != study_hash)
            return {false, "a record of another study (hash " + s.study_hash + ", this one's " +
                               study_hash + ")"};
        if (s.case_name != case_name || s.variant != variant || s.realisation != realisation)
            return {false, "realisation id mismatch: it holds " + s.case_name + "/" + s.variant +
                               " realisation " + std::to_string(s.realisation)};
        if (schema == layout::run_schema &&
            (!h5::exists(f, layout::summary) || !h5::exists(f, layout::curve)))
            return {false, "no summary or curve"};
        // Every dataset must read back whole (each is checksummed): frames, bonds, cracks,
        // maps; a damaged one anywhere makes the record not one.
        read_every_dataset(f, "");
        if (!content)
            return {true, ""};
        RecordContent& c = *content;
        c.stamp = s;
        c.summary = read_summary(f);
        c.curve = read_ragged_part(f, layout::curve);
        c.events = read_ragged_part(f, layout::events);
        c.main_crack = main_crack_path(f);
        c.failed_xy = failed_positions(f);
        const std::string edges = std::string(layout::particles_box) + "/edges";
        if (h5::exists(f, edges)) {
            const auto box =
                reading("dataset " + edges, [&] { return h5::read_doubles(f, edges); });
            if (box.size() < 2)
                throw Damage{"dataset " + edges + " has " + std::to_string(box.size()) +
                             " values, expected 2 (width, height)"};
            c.has_box = true;
            c.box_width = box[0];
            c.box_height = box[1];
        }
    } catch (const Damage& d) {
        return {false, d.reason};
    } catch (const std::exception& e) {
        return {false, std::string("unreadable: ") + e.what()};
    }
    return {true, ""};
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
    return inspect_record(path, study_hash, case_name, variant, realisation, nullptr);
}

RecordStamp read_record_stamp(const std::filesystem::path& path) {
    try {
        const Handle file = h5::open_file_read(path.string());
        return read_stamp(file.id());
    } catch (const std::exception& e) {
        throw FileError(path.string() + ": not a study record (" + e.what() + ")");
    }
}

RecordSummary read_record_summary(const std::filesystem::path& path) {
    try {
        h5::quiet_errors();
        const Handle file = h5::open_file_read(path.string());
        RecordSummary out;
        out.stamp = read_stamp(file.id());
        for (const auto& [name, v] : read_summary(file.id())) {
            if (v.kind == H5T_STRING)
                out.texts[name] = v.text;
            else
                out.numbers[name] = v.kind == H5T_INTEGER ? static_cast<double>(v.integer) : v.real;
        }
        return out;
    } catch (const Damage& d) {
        throw FileError(path.string() + ": not a readable study record (" + d.reason + ")");
    } catch (const std::exception& e) {
        throw FileError(path.string() + ": not a readable study record (" + e.what() + ")");
    }
}

namespace {

// The attributes of a cell beyond the table: a precision target's outcome, a companion's parent.
void write_cell_attributes(hid_t g, const StudyCell& cell) {
    if (!cell.cross_check_of.empty()) {
        h5::attribute(g, layout::study_cross_check_of, cell.cross_check_of);
        h5::attribute(g, layout::study_cross_check_name, cell.cross_check_name);
    }
    if (!cell.precision)
        return;
    const CellPrecision& p = *cell.precision;
    h5::attribute(g, layout::study_precision_stopped, p.stopped);
    h5::attribute(g, layout::study_precision_rounds, p.rounds);
    h5::attribute(g, layout::study_precision_quantities, p.quantities);
    h5::attribute(g, layout::study_precision_n, p.n);
    h5::attribute(g, layout::study_precision_estimate, p.estimate);
    h5::attribute(g, layout::study_precision_half_width, p.half_width);
    h5::attribute(g, layout::study_precision_target, p.target);
    h5::attribute(g, layout::study_precision_reached, p.reached);
}

} // namespace

MergeOutcome write_study_file(const std::filesystem::path& study_dir,
                              const std::vector<StudyCell>& cells, const std::string& study_hash,
                              const std::vector<std::pair<std::string, std::string>>& provenance) {
    MergeOutcome outcome;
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
                h5::attribute(g.id(), layout::study_cell_realisations,
                              static_cast<std::int64_t>(rows));
                write_cell_attributes(g.id(), cell);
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
                    // Read whole before anything of it is merged: a damaged record is left out
                    // entirely (and reported), never half merged.
                    RecordContent content;
                    RecordCheck check =
                        inspect_record(path, study_hash, cell.case_name, cell.variant,
                                       static_cast<std::int64_t>(r), &content);
                    if (check.valid) {
                        const std::string misfit = curves.misfit(content.curve, layout::curve) +
                                                   events.misfit(content.events, layout::events);
                        if (!misfit.empty())
                            check = {false, misfit};
                    }
                    if (!check.valid) {
                        table["status"].texts[r] = "missing";
                        table["message"].texts[r] = check.reason;
                        for (Ragged* ragged : {&curves, &events, &crack_paths, &failed})
                            ragged->append_empty();
                        if (check.reason != "missing")
                            outcome.damaged.push_back({path, check.reason});
                        continue;
                    }
                    ++outcome.merged;
                    const RecordStamp& s = content.stamp;
                    table["status"].texts[r] = s.status;
                    table["message"].texts[r] = s.message;
                    table["run_time"].reals[r] = s.run_time;
                    table["host"].texts[r] = s.host;
                    for (const auto& [name, v] : content.summary) {
                        auto [it, fresh] = table.try_emplace(name);
                        Column& c = it->second;
                        if (fresh) {
                            c.kind = v.kind;
                            c.resize(rows);
                            summary_order.push_back(name);
                        }
                        // (a column keeps the kind of its first record; another kind converts)
                        if (c.kind == H5T_STRING)
                            c.texts[r] = v.kind == H5T_STRING    ? v.text
                                         : v.kind == H5T_INTEGER ? std::to_string(v.integer)
                                                                 : std::to_string(v.real);
                        else if (c.kind == H5T_INTEGER)
                            c.integers[r] = v.kind == H5T_INTEGER ? v.integer
                                            : v.kind == H5T_FLOAT && std::isfinite(v.real)
                                                ? static_cast<std::int64_t>(v.real)
                                                : -1;
                        else
                            c.reals[r] = v.kind == H5T_FLOAT     ? v.real
                                         : v.kind == H5T_INTEGER ? static_cast<double>(v.integer)
                                                                 : not_a_number;
                    }
                    curves.append(content.curve);
                    events.append(content.events);
                    crack_paths.append_points(content.main_crack);
                    failed.append_points(content.failed_xy);
                    if (!box_written && content.has_box) {
                        // the specimen's extent, [0, width] x [0, height]: the frame of the
                        // cell's maps (the first run record's; a cell's specimens share it)
                        h5::attribute(g.id(), layout::study_box_width, content.box_width);
                        h5::attribute(g.id(), layout::study_box_height, content.box_height);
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
    return outcome;
}

} // namespace cdem::io
