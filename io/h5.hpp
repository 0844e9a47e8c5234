// Thin RAII over the HDF5 C API: just what the writers of io/ need. Every failure throws
// H5Error naming the object, so a caller can remove a partial file and report.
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
void attribute(hid_t object, const std::string& name, const std::vector<std::string>& values);

std::vector<double> read_doubles(hid_t parent, const std::string& name);
std::string read_string_attribute(hid_t object, const std::string& name);
double read_double_attribute(hid_t object, const std::string& name);
std::int64_t read_int_attribute(hid_t object, const std::string& name);

} // namespace cdem::h5
