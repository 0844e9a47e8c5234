// Thin RAII over the HDF5 C API: just what the writers of io/ need. Every failure throws
// H5Error naming the object and what the library said (its innermost error), so a caller can
// remove a partial file and report.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace cdem::h5 {

class H5Error : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

class Handle {
  public:
    Handle() = default;
    Handle(hid_t id, herr_t (*close)(hid_t), const std::string& what);
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = H5I_INVALID_HID; }
    Handle& operator=(Handle&& o) noexcept;
    ~Handle();
    [[nodiscard]] hid_t id() const { return id_; }

  private:
    hid_t id_ = H5I_INVALID_HID;
    herr_t (*close_)(hid_t) = nullptr;
};

// HDF5 prints its error stack to stderr by default; cdem reports errors itself.
void quiet_errors();

Handle create_file(const std::string& path);
Handle open_file_read(const std::string& path);
// Creates the group and any missing parents.
Handle create_group(hid_t parent, const std::string& path);

void write(hid_t parent, const std::string& name, const std::vector<double>& data,
           const std::vector<hsize_t>& shape);
void write(hid_t parent, const std::string& name, const std::vector<std::int64_t>& data,
           const std::vector<hsize_t>& shape);
void write(hid_t parent, const std::string& name, const std::vector<std::int32_t>& data,
           const std::vector<hsize_t>& shape);

void attribute(hid_t object, const std::string& name, const std::string& value);
void attribute(hid_t object, const std::string& name, double value);
void attribute(hid_t object, const std::string& name, std::int64_t value);
void attribute(hid_t object, const std::string& name, const std::vector<std::int32_t>& values);
void attribute(hid_t object, const std::string& name, const std::vector<std::int64_t>& values);
void attribute(hid_t object, const std::string& name, const std::vector<double>& values);
void attribute(hid_t object, const std::string& name, const std::vector<std::string>& values);

// Variable-length UTF-8 strings, one dimension (no checksum filter: HDF5 would checksum only
// the heap references).
void write(hid_t parent, const std::string& name, const std::vector<std::string>& data);

std::vector<double> read_doubles(hid_t parent, const std::string& name);
std::vector<std::int64_t> read_int64s(hid_t parent, const std::string& name);
std::vector<std::string> read_strings(hid_t parent, const std::string& name);
// Reads a dataset whole in its own type and drops it: throws if any of it cannot be read (a
// checksum that fails, a chunk beyond the end of the file).
void read_whole(hid_t parent, const std::string& name);
// The dimensions of a dataset.
std::vector<hsize_t> shape_of(hid_t parent, const std::string& name);
// Whether the dataset's (or the attribute's) type is an integer, a float or a string.
H5T_class_t dataset_class(hid_t parent, const std::string& name);
H5T_class_t attribute_class(hid_t object, const std::string& name);
// Names of the attributes of an object and of the links in a group, in name order.
std::vector<std::string> attribute_names(hid_t object);
std::vector<std::string> link_names(hid_t group);
// Whether a link path exists (every intermediate group included).
bool exists(hid_t parent, const std::string& path);
Handle open_group(hid_t parent, const std::string& path);
std::string read_string_attribute(hid_t object, const std::string& name);
std::vector<std::string> read_string_array_attribute(hid_t object, const std::string& name);
double read_double_attribute(hid_t object, const std::string& name);
std::int64_t read_int_attribute(hid_t object, const std::string& name);
// One-dimensional numeric attributes (integers converted by HDF5 where the type differs).
std::vector<double> read_double_array_attribute(hid_t object, const std::string& name);
std::vector<std::int64_t> read_int_array_attribute(hid_t object, const std::string& name);

} // namespace cdem::h5
