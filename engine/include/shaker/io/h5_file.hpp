#pragma once
// Thin RAII layer over the HDF5 C API: just what shaker's output needs (groups, scalar
// attributes, fixed arrays, and datasets that grow by appending, chunked and compressed,
// so that a run's file can be read while it is written and keeps what was flushed).
#include <hdf5.h>

#include <cstdint>
#include <span>
#include <string>
#include <utility>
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
  // Gives up ownership: the caller closes the identifier.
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
  // Fails if the file exists. `user_block` bytes (0, or a power of two >= 512) at the
  // start of the file are left to the caller; HDF5 neither reads nor writes them.
  static File create(const std::string& path, std::size_t user_block = 0);
  static File open_read(const std::string& path);
  static File open_write(const std::string& path);  // an existing file, to append to
  // A read-only file held in memory: `image` is its bytes as on disk (copied), `name` what
  // file_name() reports. HDF5 then reads exactly the bytes the caller has checked.
  static File open_image(const std::string& name, std::span<const char> image);
  File() = default;
  hid_t id() const { return h_.get(); }
  void flush() const;
  // Closes now and throws if HDF5 cannot write what it still buffers; the destructor
  // would drop that error. Throws std::logic_error if objects of the file are still open
  // (HDF5 would keep the file open, and writing, until they close).
  void close();

 private:
  Handle h_;
};

// Opens the group at `path` (e.g. "/profiles", or "window" relative to the group `file`),
// creating it if needed.
Handle group(hid_t file, const std::string& path);
// Opens an existing group; throws if it is missing (read-only files cannot create it).
Handle open_group(hid_t loc, const std::string& path);

// For messages about a file read: its name, the path of the object `loc` in it, its size.
std::string file_name(hid_t loc);
std::string object_name(hid_t loc);
std::uint64_t file_size(hid_t loc);
std::vector<std::string> attribute_names(hid_t loc);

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

// Reads of files that may be damaged or crafted. Every read above checks the dataset's
// shape (1D or scalar), its type class (a float for doubles, an integer for the rest) and,
// when it is stored unchunked, that the file is large enough to hold the values it
// claims, before allocating for them. length() is that check without the read, and holds
// for chunked datasets too, so a count from it bounds the allocation of any read. The
// overloads with `count` refuse a dataset of any other length.
std::size_t length(hid_t loc, const std::string& name);
std::vector<double> read_doubles(hid_t loc, const std::string& name, std::size_t count);
std::vector<std::uint32_t> read_uint32s(hid_t loc, const std::string& name, std::size_t count);
std::vector<std::uint8_t> read_uint8s(hid_t loc, const std::string& name, std::size_t count);
std::vector<std::uint64_t> read_uint64s(hid_t loc, const std::string& name, std::size_t count);
// A 2D double dataset (an appended one: rho(x, t)), row after row.
struct Rows {
  std::size_t rows = 0, width = 0;
  std::vector<double> values;  // rows x width
};
Rows read_double_rows(hid_t loc, const std::string& name);
bool exists(hid_t loc, const std::string& name);  // a link (group or dataset)
// Every dataset under `loc`, by its absolute path, with its number of dimensions.
std::vector<std::pair<std::string, int>> datasets(hid_t loc);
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
