#include "h5.hpp"

#include <algorithm>

namespace cdem::h5 {

namespace {
herr_t innermost_error(unsigned, const H5E_error2_t* e, void* out) {
    auto* text = static_cast<std::string*>(out);
    if (text->empty() && e->desc && *e->desc)
        *text = e->desc;
    return 0;
}

// What the library says went wrong, from its error stack (not printed: quiet_errors), e.g.
// "truncated file: eof = ..." or "data error detected by Fletcher32 checksum"; appended to the
// message as " (...)".
std::string failure_detail() {
    std::string text;
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost_error, &text);
    return text.empty() ? "" : " (" + text + ")";
}

hid_t checked(hid_t id, const std::string& what) {
    if (id < 0)
        throw H5Error("HDF5: cannot " + what + failure_detail());
    return id;
}
void checked_status(herr_t status, const std::string& what) {
    if (status < 0)
        throw H5Error("HDF5: cannot " + what + failure_detail());
}

Handle variable_string_type() {
    Handle t(H5Tcopy(H5T_C_S1), H5Tclose, "copy the string type");
    checked_status(H5Tset_size(t.id(), H5T_VARIABLE), "size a string type");
    checked_status(H5Tset_cset(t.id(), H5T_CSET_UTF8), "set UTF-8");
    return t;
}

// HDF5 stamps object headers with modification times by default; without them the same run
// writes the same bytes, which the determinism tests compare.
Handle untimed(hid_t property_class) {
    Handle p(H5Pcreate(property_class), H5Pclose, "create object properties");
    checked_status(H5Pset_obj_track_times(p.id(), 0), "turn off object time stamps");
    return p;
}

template <class T>
void write_array(hid_t parent, const std::string& name, const T* data,
                 const std::vector<hsize_t>& shape, hid_t type) {
    Handle space(H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr), H5Sclose,
                 "create the dataspace of " + name);
    const Handle properties = untimed(H5P_DATASET_CREATE);
    // Every non-empty dataset is one chunk with a Fletcher-32 checksum, so that a corrupted file
    // fails on read instead of handing back damaged numbers (HDF5 checks no raw data otherwise).
    const bool empty = std::any_of(shape.begin(), shape.end(), [](hsize_t d) { return d == 0; });
    if (!empty) {
        checked_status(H5Pset_chunk(properties.id(), static_cast<int>(shape.size()), shape.data()),
                       "chunk dataset " + name);
        checked_status(H5Pset_fletcher32(properties.id()), "checksum dataset " + name);
    }
    Handle set(H5Dcreate2(parent, name.c_str(), type, space.id(), H5P_DEFAULT, properties.id(),
                          H5P_DEFAULT),
               H5Dclose, "create dataset " + name);
    checked_status(H5Dwrite(set.id(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
                   "write dataset " + name);
}

template <class T>
void write_scalar_attribute(hid_t object, const std::string& name, const T& value, hid_t type) {
    Handle space(H5Screate(H5S_SCALAR), H5Sclose, "create a scalar dataspace");
    Handle a(H5Acreate2(object, name.c_str(), type, space.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
             "create attribute " + name);
    checked_status(H5Awrite(a.id(), type, &value), "write attribute " + name);
}
} // namespace

Handle::Handle(hid_t id, herr_t (*close)(hid_t), const std::string& what)
    : id_(checked(id, what)), close_(close) {}

Handle& Handle::operator=(Handle&& o) noexcept {
    if (this != &o) {
        if (id_ >= 0 && close_)
            close_(id_);
        id_ = o.id_;
        close_ = o.close_;
        o.id_ = H5I_INVALID_HID;
    }
    return *this;
}

Handle::~Handle() {
    if (id_ >= 0 && close_)
        close_(id_);
}

void quiet_errors() {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

Handle create_file(const std::string& path) {
    quiet_errors();
    return Handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
                  "create file " + path);
}

Handle open_file_read(const std::string& path) {
    quiet_errors();
    return Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
                  "open file " + path);
}

Handle create_group(hid_t parent, const std::string& path) {
    Handle links(H5Pcreate(H5P_LINK_CREATE), H5Pclose, "create link properties");
    checked_status(H5Pset_create_intermediate_group(links.id(), 1), "set intermediate groups");
    const Handle properties = untimed(H5P_GROUP_CREATE);
    return Handle(H5Gcreate2(parent, path.c_str(), links.id(), properties.id(), H5P_DEFAULT),
                  H5Gclose, "create group " + path);
}

void write(hid_t parent, const std::string& name, const std::vector<double>& data,
           const std::vector<hsize_t>& shape) {
    write_array(parent, name, data.data(), shape, H5T_NATIVE_DOUBLE);
}
void write(hid_t parent, const std::string& name, const std::vector<std::int64_t>& data,
           const std::vector<hsize_t>& shape) {
    write_array(parent, name, data.data(), shape, H5T_NATIVE_INT64);
}
void write(hid_t parent, const std::string& name, const std::vector<std::int32_t>& data,
           const std::vector<hsize_t>& shape) {
    write_array(parent, name, data.data(), shape, H5T_NATIVE_INT32);
}

void attribute(hid_t object, const std::string& name, const std::string& value) {
    const Handle type = variable_string_type();
    const char* text = value.c_str();
    write_scalar_attribute(object, name, text, type.id());
}
void attribute(hid_t object, const std::string& name, double value) {
    write_scalar_attribute(object, name, value, H5T_NATIVE_DOUBLE);
}
void attribute(hid_t object, const std::string& name, std::int64_t value) {
    write_scalar_attribute(object, name, value, H5T_NATIVE_INT64);
}
namespace {
template <class T>
void write_array_attribute(hid_t object, const std::string& name, const std::vector<T>& values,
                           hid_t type) {
    const hsize_t n = values.size();
    Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose, "create a dataspace");
    Handle a(H5Acreate2(object, name.c_str(), type, space.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
             "create attribute " + name);
    checked_status(H5Awrite(a.id(), type, values.data()), "write attribute " + name);
}

template <class T>
std::vector<T> read_array_attribute(hid_t object, const std::string& name, hid_t type) {
    Handle a(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose, "open attribute " + name);
    Handle space(H5Aget_space(a.id()), H5Sclose, "read the dataspace of attribute " + name);
    const hssize_t n = H5Sget_simple_extent_npoints(space.id());
    if (n < 0)
        throw H5Error("HDF5: cannot read the extent of attribute " + name);
    std::vector<T> values(static_cast<std::size_t>(n));
    if (n > 0)
        checked_status(H5Aread(a.id(), type, values.data()), "read attribute " + name);
    return values;
}
} // namespace

void attribute(hid_t object, const std::string& name, const std::vector<std::int32_t>& values) {
    write_array_attribute(object, name, values, H5T_NATIVE_INT32);
}
void attribute(hid_t object, const std::string& name, const std::vector<std::int64_t>& values) {
    write_array_attribute(object, name, values, H5T_NATIVE_INT64);
}
void attribute(hid_t object, const std::string& name, const std::vector<double>& values) {
    write_array_attribute(object, name, values, H5T_NATIVE_DOUBLE);
}
void attribute(hid_t object, const std::string& name, const std::vector<std::string>& values) {
    const Handle type = variable_string_type();
    std::vector<const char*> texts;
    for (const auto& v : values)
        texts.push_back(v.c_str());
    const hsize_t n = texts.size();
    Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose, "create a dataspace");
    Handle a(H5Acreate2(object, name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT),
             H5Aclose, "create attribute " + name);
    checked_status(H5Awrite(a.id(), type.id(), texts.data()), "write attribute " + name);
}

std::vector<double> read_doubles(hid_t parent, const std::string& name) {
    Handle set(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose, "open dataset " + name);
    Handle space(H5Dget_space(set.id()), H5Sclose, "read the dataspace of " + name);
    const hssize_t n = H5Sget_simple_extent_npoints(space.id());
    std::vector<double> data(static_cast<std::size_t>(n));
    checked_status(H5Dread(set.id(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()),
                   "read dataset " + name);
    return data;
}

void write(hid_t parent, const std::string& name, const std::vector<std::string>& data) {
    const Handle type = variable_string_type();
    std::vector<const char*> texts;
    for (const auto& v : data)
        texts.push_back(v.c_str());
    const hsize_t n = texts.size();
    Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose, "create the dataspace of " + name);
    const Handle properties = untimed(H5P_DATASET_CREATE);
    Handle set(H5Dcreate2(parent, name.c_str(), type.id(), space.id(), H5P_DEFAULT, properties.id(),
                          H5P_DEFAULT),
               H5Dclose, "create dataset " + name);
    if (n > 0)
        checked_status(H5Dwrite(set.id(), type.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, texts.data()),
                       "write dataset " + name);
}

void read_whole(hid_t parent, const std::string& name) {
    Handle set(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose, "open dataset " + name);
    Handle type(H5Dget_type(set.id()), H5Tclose, "read the type of " + name);
    if (H5Tis_variable_str(type.id()) > 0) {
        (void)read_strings(parent, name);
        return;
    }
    if (H5Tdetect_class(type.id(), H5T_VLEN) > 0)
        return; // (cdem writes none: no sequences to reclaim)
    Handle space(H5Dget_space(set.id()), H5Sclose, "read the dataspace of " + name);
    const hssize_t n = H5Sget_simple_extent_npoints(space.id());
    const std::size_t size = H5Tget_size(type.id());
    if (n < 0 || size == 0)
        throw H5Error("HDF5: cannot read the extent of dataset " + name);
    std::vector<unsigned char> data(static_cast<std::size_t>(n) * size);
    if (n > 0)
        checked_status(H5Dread(set.id(), type.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()),
                       "read dataset " + name);
}

std::vector<std::int64_t> read_int64s(hid_t parent, const std::string& name) {
    Handle set(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose, "open dataset " + name);
    Handle space(H5Dget_space(set.id()), H5Sclose, "read the dataspace of " + name);
    const hssize_t n = H5Sget_simple_extent_npoints(space.id());
    std::vector<std::int64_t> data(static_cast<std::size_t>(n));
    checked_status(H5Dread(set.id(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()),
                   "read dataset " + name);
    return data;
}

std::vector<std::string> read_strings(hid_t parent, const std::string& name) {
    Handle set(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose, "open dataset " + name);
    Handle space(H5Dget_space(set.id()), H5Sclose, "read the dataspace of " + name);
    const hssize_t n = H5Sget_simple_extent_npoints(space.id());
    std::vector<char*> texts(static_cast<std::size_t>(n), nullptr);
    const Handle type = variable_string_type();
    if (n > 0)
        checked_status(H5Dread(set.id(), type.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, texts.data()),
                       "read dataset " + name);
    std::vector<std::string> out;
    for (char* t : texts) {
        out.emplace_back(t ? t : "");
        H5free_memory(t);
    }
    return out;
}

std::vector<hsize_t> shape_of(hid_t parent, const std::string& name) {
    Handle set(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose, "open dataset " + name);
    Handle space(H5Dget_space(set.id()), H5Sclose, "read the dataspace of " + name);
    const int rank = H5Sget_simple_extent_ndims(space.id());
    if (rank < 0)
        throw H5Error("HDF5: cannot read the rank of " + name);
    std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
    H5Sget_simple_extent_dims(space.id(), dims.data(), nullptr);
    return dims;
}

H5T_class_t dataset_class(hid_t parent, const std::string& name) {
    Handle set(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose, "open dataset " + name);
    Handle type(H5Dget_type(set.id()), H5Tclose, "read the type of " + name);
    return H5Tget_class(type.id());
}

H5T_class_t attribute_class(hid_t object, const std::string& name) {
    Handle a(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose, "open attribute " + name);
    Handle type(H5Aget_type(a.id()), H5Tclose, "read the type of attribute " + name);
    return H5Tget_class(type.id());
}

namespace {
herr_t collect_name(hid_t, const char* name, const void*, void* out) {
    static_cast<std::vector<std::string>*>(out)->emplace_back(name);
    return 0;
}
herr_t collect_attribute_name(hid_t, const char* name, const H5A_info_t*, void* out) {
    return collect_name(0, name, nullptr, out);
}
herr_t collect_link_name(hid_t, const char* name, const H5L_info_t*, void* out) {
    return collect_name(0, name, nullptr, out);
}
} // namespace

std::vector<std::string> attribute_names(hid_t object) {
    std::vector<std::string> names;
    hsize_t index = 0;
    checked_status(
        H5Aiterate2(object, H5_INDEX_NAME, H5_ITER_INC, &index, collect_attribute_name, &names),
        "list attributes");
    return names;
}

std::vector<std::string> link_names(hid_t group) {
    std::vector<std::string> names;
    hsize_t index = 0;
    checked_status(H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, &index, collect_link_name, &names),
                   "list the links of a group");
    return names;
}

bool exists(hid_t parent, const std::string& path) {
    std::size_t from = path.front() == '/' ? 1 : 0;
    while (from <= path.size()) {
        const std::size_t slash = path.find('/', from);
        const std::string prefix = path.substr(0, slash == std::string::npos ? path.size() : slash);
        if (H5Lexists(parent, prefix.c_str(), H5P_DEFAULT) <= 0)
            return false;
        if (slash == std::string::npos)
            return true;
        from = slash + 1;
    }
    return true;
}

Handle open_group(hid_t parent, const std::string& path) {
    return Handle(H5Gopen2(parent, path.c_str(), H5P_DEFAULT), H5Gclose, "open group " + path);
}

std::string read_string_attribute(hid_t object, const std::string& name) {
    Handle a(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose, "open attribute " + name);
    const Handle type = variable_string_type();
    char* text = nullptr;
    checked_status(H5Aread(a.id(), type.id(), &text), "read attribute " + name);
    std::string value = text ? text : "";
    H5free_memory(text);
    return value;
}

std::vector<std::string> read_string_array_attribute(hid_t object, const std::string& name) {
    Handle a(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose, "open attribute " + name);
    Handle space(H5Aget_space(a.id()), H5Sclose, "read the dataspace of attribute " + name);
    const hssize_t n = H5Sget_simple_extent_npoints(space.id());
    std::vector<char*> texts(static_cast<std::size_t>(n), nullptr);
    const Handle type = variable_string_type();
    if (n > 0)
        checked_status(H5Aread(a.id(), type.id(), texts.data()), "read attribute " + name);
    std::vector<std::string> out;
    for (char* t : texts) {
        out.emplace_back(t ? t : "");
        H5free_memory(t);
    }
    return out;
}

double read_double_attribute(hid_t object, const std::string& name) {
    Handle a(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose, "open attribute " + name);
    double v = 0.0;
    checked_status(H5Aread(a.id(), H5T_NATIVE_DOUBLE, &v), "read attribute " + name);
    return v;
}

std::int64_t read_int_attribute(hid_t object, const std::string& name) {
    Handle a(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose, "open attribute " + name);
    std::int64_t v = 0;
    checked_status(H5Aread(a.id(), H5T_NATIVE_INT64, &v), "read attribute " + name);
    return v;
}

std::vector<double> read_double_array_attribute(hid_t object, const std::string& name) {
    return read_array_attribute<double>(object, name, H5T_NATIVE_DOUBLE);
}

std::vector<std::int64_t> read_int_array_attribute(hid_t object, const std::string& name) {
    return read_array_attribute<std::int64_t>(object, name, H5T_NATIVE_INT64);
}

} // namespace cdem::h5
