#pragma once
// Thin RAII layer over the HDF5 C API: just what shaker's output needs (groups, scalar
// attributes, fixed arrays, and datasets that grow by appending, chunked and compressed,
// so that a run's file can be read while it is written and keeps what was flushed).
#include <hdf5.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace shaker::h5 {

// Owns one HDF5 identifier and closes it with the right H5*close.
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  Handle(Handle&& o) noexcept : id_(o.id_) { o.id_ = H5I_INVALID_HID; }
  Handle& operator=(Handle&& o) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle();
  hid_t get() const { return id_; }
  hid_t release() {
    const hid_t id = id_;
    id_ = H5I_INVALID_HID;
    return id;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
};

class File {
 public:
  static File create(const std::string& path);  // fails if the file exists
  static File open_read(const std::string& path);
  static File open_write(const std::string& path);  // an existing file, to append to
  File() = default;
  hid_t id() const { return h_.get(); }
  void flush() const;
  void close();  // throws if the file could not be written out completely

 private:
  Handle h_;
};

// Opens the group at `path` (e.g. "/profiles", or "window" relative to the group `file`),
// creating it if needed.
Handle group(hid_t file, const std::string& path);

void set_attribute(hid_t loc, const std::string& name, double value);
void set_attribute(hid_t loc, const std::string& name, std::int64_t value);
void set_attribute(hid_t loc, const std::string& name, const std::string& value);

double read_double_attribute(hid_t loc, const std::string& name);
std::int64_t read_int_attribute(hid_t loc, const std::string& name);
std::string read_string_attribute(hid_t loc, const std::string& name);

void write_array(hid_t loc, const std::string& name, std::span<const double> values);
void write_array(hid_t loc, const std::string& name, std::span<const std::uint32_t> values);
void write_array(hid_t loc, const std::string& name, std::span<const std::uint8_t> values);
void write_array(hid_t loc, const std::string& name, std::span<const std::uint64_t> values);
std::vector<double> read_doubles(hid_t loc, const std::string& name);
std::vector<std::uint32_t> read_uint32s(hid_t loc, const std::string& name);
std::vector<std::uint8_t> read_uint8s(hid_t loc, const std::string& name);
std::vector<std::uint64_t> read_uint64s(hid_t loc, const std::string& name);
bool exists(hid_t loc, const std::string& name);  // a link (group or dataset)
bool has_attribute(hid_t loc, const std::string& name);
void remove(hid_t loc, const std::string& name);

// A double dataset of shape (rows, width) that grows by whole rows (width 0: 1D).
class AppendableDataset {
 public:
  AppendableDataset(hid_t loc, const std::string& name, std::size_t width, std::size_t chunk_rows,
                    bool compress);
  // Reopens an existing dataset to keep appending (continued runs).
  static AppendableDataset reopen(hid_t loc, const std::string& name);
  void append(std::span<const double> row);  // row.size() == max(width, 1)
  std::size_t rows() const { return rows_; }
  void truncate(std::size_t rows);  // drops rows written after a checkpoint

 private:
  AppendableDataset() = default;
  Handle set_;
  std::size_t width_ = 0, rows_ = 0;
};

}  // namespace shaker::h5
