#include "shaker/io/h5_file.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <optional>
#include <stdexcept>
#include <type_traits>

#include "shaker/util/physical_memory.hpp"

namespace shaker::h5 {

namespace {

// Errors are reported by the exceptions below, in one line; HDF5's own stack dump would
// bury them. HDF5's exit handler is not installed: when a write has failed (disk full)
// the file cannot be closed, and the handler then crashes closing it again at exit. Every
// file is closed by its owner, so there is nothing left for the handler to do.
void silence_library_errors() {
  static const bool once = [] {
    H5dont_atexit();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)once;
}

void check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error("HDF5 error: " + what);
}
hid_t check_id(hid_t id, const std::string& what) {
  if (id < 0) throw std::runtime_error("HDF5 error: " + what);
  return id;
}

void close_id(hid_t id) {
  if (id < 0 || H5Iis_valid(id) <= 0) return;
  switch (H5Iget_type(id)) {
    case H5I_FILE: H5Fclose(id); break;
    case H5I_GROUP: H5Gclose(id); break;
    case H5I_DATASET: H5Dclose(id); break;
    case H5I_DATASPACE: H5Sclose(id); break;
    case H5I_DATATYPE: H5Tclose(id); break;
    case H5I_ATTR: H5Aclose(id); break;
    case H5I_GENPROP_LST: H5Pclose(id); break;
    default: break;
  }
}

Handle scalar_attribute(hid_t loc, const std::string& name, hid_t type) {
  if (H5Aexists(loc, name.c_str()) > 0) check(H5Adelete(loc, name.c_str()), "delete attribute " + name);
  Handle space(check_id(H5Screate(H5S_SCALAR), "dataspace"));
  return Handle(check_id(H5Acreate2(loc, name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                         "create attribute " + name));
}

template <class T>
void write_1d(hid_t loc, const std::string& name, std::span<const T> values, hid_t file_type, hid_t mem_type) {
  const hsize_t dims[1] = {values.size()};
  Handle space(check_id(H5Screate_simple(1, dims, nullptr), "dataspace"));
  Handle set(check_id(H5Dcreate2(loc, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                      "create dataset " + name));
  if (!values.empty()) check(H5Dwrite(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), "write " + name);
}

std::uint64_t size_of_file(hid_t loc) {
  Handle f(check_id(H5Iget_file_id(loc), "file of an object"));
  hsize_t size = 0;
  check(H5Fget_filesize(f.get(), &size), "size of a file");
  return size;
}

// The number of values of the 1D (or scalar) dataset `set`, after checking its type class
// and, unless it is chunked and `bound_chunked` is false, that the file can hold them: a
// damaged or crafted extent must fail here, not in an allocation of its size.
std::size_t checked_length(hid_t set, const std::string& name, H5T_class_t type_class, bool bound_chunked) {
  Handle space(check_id(H5Dget_space(set), "dataspace of " + name));
  std::size_t n = 0;
  switch (H5Sget_simple_extent_type(space.get())) {
    case H5S_SCALAR: n = 1; break;
    case H5S_NULL: n = 0; break;
    case H5S_SIMPLE: {
      if (H5Sget_simple_extent_ndims(space.get()) != 1) throw std::runtime_error("dataset " + name + " is not 1D");
      hsize_t dims[1] = {0};
      check(H5Sget_simple_extent_dims(space.get(), dims, nullptr), "extent of " + name);
      n = dims[0];
      break;
    }
    default: throw std::runtime_error("HDF5 error: dataspace of " + name);
  }
  Handle type(check_id(H5Dget_type(set), "type of " + name));
  if (H5Tget_class(type.get()) != type_class)
    throw std::runtime_error("dataset " + name + (type_class == H5T_FLOAT ? " does not hold floating-point numbers"
                                                                          : " does not hold integers"));
  Handle props(check_id(H5Dget_create_plist(set), "properties of " + name));
  const std::size_t value_bytes = H5Tget_size(type.get());
  const std::uint64_t file_bytes = size_of_file(set);
  if ((bound_chunked || H5Pget_layout(props.get()) != H5D_CHUNKED) && value_bytes > 0 &&
      n > file_bytes / value_bytes)
    throw std::runtime_error("dataset " + name + " claims " + std::to_string(n) + " values, more than the " +
                             std::to_string(file_bytes) + "-byte file holds");
  return n;
}

template <class T>
constexpr H5T_class_t class_of() {
  return std::is_floating_point_v<T> ? H5T_FLOAT : H5T_INTEGER;
}

// `count`: the length the dataset must have (checked before allocating); none: any.
// A damaged or crafted file can declare a dataset far larger than itself (a chunked one
// whose chunks were never written reads as zeros): refuse one that would not fit in half
// of this machine's memory, rather than die in the allocation.
void check_fits_in_memory(const std::string& name, double bytes) {
  const double memory = physical_memory_bytes();
  if (memory > 0 && bytes > memory / 2) {
    char text[160];
    std::snprintf(text, sizeof text, "dataset %s declares %.3g GB, more than half of this machine's memory (%.3g GB)",
                  name.c_str(), bytes / 1e9, memory / 1e9);
    throw std::runtime_error(text);
  }
}

template <class T>
std::vector<T> read_1d(hid_t loc, const std::string& name, hid_t mem_type, std::optional<std::size_t> count = {}) {
  Handle set(check_id(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), "open dataset " + name));
  const std::size_t n = checked_length(set.get(), name, class_of<T>(), false);
  if (count && n != *count)
    throw std::runtime_error("dataset " + name + " has " + std::to_string(n) + " values, expected " +
                             std::to_string(*count));
  check_fits_in_memory(name, double(n) * sizeof(T));
  std::vector<T> out(n);
  if (n > 0) check(H5Dread(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), "read " + name);
  return out;
}

// An attribute holding one value of the type class `type_class` (H5T_NO_CLASS: any number).
Handle scalar_to_read(hid_t loc, const std::string& name, H5T_class_t type_class) {
  Handle a(check_id(H5Aopen(loc, name.c_str(), H5P_DEFAULT), "open attribute " + name));
  Handle space(check_id(H5Aget_space(a.get()), "dataspace of attribute " + name));
  if (H5Sget_simple_extent_npoints(space.get()) != 1)
    throw std::runtime_error("attribute " + name + " does not hold exactly one value");
  Handle type(check_id(H5Aget_type(a.get()), "type of attribute " + name));
  const H5T_class_t c = H5Tget_class(type.get());
  const bool number = c == H5T_INTEGER || c == H5T_FLOAT;
  if (type_class == H5T_NO_CLASS ? !number : c != type_class)
    throw std::runtime_error("attribute " + name + " is of the wrong type");
  return a;
}

}  // namespace

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    close_id(id_);
    id_ = o.id_;
    o.id_ = H5I_INVALID_HID;
  }
  return *this;
}
Handle::~Handle() { close_id(id_); }

File File::create(const std::string& path, std::size_t user_block) {
  silence_library_errors();
  Handle props(check_id(H5Pcreate(H5P_FILE_CREATE), "file creation properties"));
  if (user_block > 0) check(H5Pset_userblock(props.get(), user_block), "user block of " + path);
  File f;
  f.h_ = Handle(check_id(H5Fcreate(path.c_str(), H5F_ACC_EXCL, props.get(), H5P_DEFAULT), "create " + path));
  return f;
}

File File::open_read(const std::string& path) {
  silence_library_errors();
  File f;
  f.h_ = Handle(check_id(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "open " + path));
  return f;
}

File File::open_write(const std::string& path) {
  silence_library_errors();
  File f;
  f.h_ = Handle(check_id(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), "open " + path));
  return f;
}

File File::open_image(const std::string& name, std::span<const char> image) {
  silence_library_errors();
  Handle props(check_id(H5Pcreate(H5P_FILE_ACCESS), "file access properties"));
  // Read-only, no backing store: nothing is ever written back to `name`.
  check(H5Pset_fapl_core(props.get(), 1 << 16, false), "in-memory driver");
  check(H5Pset_file_image(props.get(), const_cast<char*>(image.data()), image.size()), "image of " + name);
  // The in-memory driver refuses an image whose name opens as a file on disk; "<name>/"
  // never does (it is not a directory: the caller read it as a file), and file_name()
  // drops the '/' again.
  const std::string image_name = name + "/";
  File f;
  f.h_ = Handle(check_id(H5Fopen(image_name.c_str(), H5F_ACC_RDONLY, props.get()), "open " + name));
  return f;
}

void File::flush() const { check(H5Fflush(h_.get(), H5F_SCOPE_GLOBAL), "flush"); }
void File::close() {
  const hid_t id = h_.get();
  // With objects still open, H5Fclose would leave the file open until they close.
  const ssize_t open = H5Fget_obj_count(id, H5F_OBJ_ALL | H5F_OBJ_LOCAL);
  if (open != 1) throw std::logic_error("HDF5: closing a file with " + std::to_string(open - 1) + " objects open");
  check(H5Fclose(h_.release()), "close");
}

Handle group(hid_t file, const std::string& path) {
  // H5Lexists needs every parent to exist, so walk down one component at a time, from the
  // root for an absolute path, else from `file` itself (a file or a group).
  Handle current(check_id(H5Gopen2(file, path.starts_with('/') ? "/" : ".", H5P_DEFAULT), "open group"));
  std::size_t begin = 0;
  while (begin < path.size()) {
    std::size_t end = path.find('/', begin);
    if (end == std::string::npos) end = path.size();
    const std::string name = path.substr(begin, end - begin);
    begin = end + 1;
    if (name.empty()) continue;
    const hid_t next = H5Lexists(current.get(), name.c_str(), H5P_DEFAULT) > 0
                           ? H5Gopen2(current.get(), name.c_str(), H5P_DEFAULT)
                           : H5Gcreate2(current.get(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    current = Handle(check_id(next, "group " + path));
  }
  return current;
}

Handle open_group(hid_t loc, const std::string& path) {
  if (path != "/" && path != "." && H5Lexists(loc, path.c_str(), H5P_DEFAULT) <= 0)
    throw std::runtime_error("group " + path + " is missing");
  Handle g(check_id(H5Gopen2(loc, path.c_str(), H5P_DEFAULT), "open group " + path));
  return g;
}

std::string file_name(hid_t loc) {
  const ssize_t n = H5Fget_name(loc, nullptr, 0);
  if (n < 0) return "(unknown file)";
  std::string name(static_cast<std::size_t>(n) + 1, '\0');
  H5Fget_name(loc, name.data(), name.size());
  name.resize(static_cast<std::size_t>(n));
  if (name.ends_with('/')) name.pop_back();  // a file opened with open_image
  return name;
}

std::string object_name(hid_t loc) {
  const ssize_t n = H5Iget_name(loc, nullptr, 0);
  if (n <= 0) return "";
  std::string name(static_cast<std::size_t>(n) + 1, '\0');
  H5Iget_name(loc, name.data(), name.size());
  name.resize(static_cast<std::size_t>(n));
  return name;
}

std::uint64_t file_size(hid_t loc) { return size_of_file(loc); }

std::vector<std::string> attribute_names(hid_t loc) {
  const int count = H5Aget_num_attrs(loc);
  if (count < 0) throw std::runtime_error("HDF5 error: attributes of " + object_name(loc));
  std::vector<std::string> names;
  for (int k = 0; k < count; ++k) {
    const auto at = static_cast<hsize_t>(k);
    const ssize_t n = H5Aget_name_by_idx(loc, ".", H5_INDEX_NAME, H5_ITER_INC, at, nullptr, 0, H5P_DEFAULT);
    if (n < 0) throw std::runtime_error("HDF5 error: attribute names of " + object_name(loc));
    std::string name(static_cast<std::size_t>(n) + 1, '\0');
    H5Aget_name_by_idx(loc, ".", H5_INDEX_NAME, H5_ITER_INC, at, name.data(), name.size(), H5P_DEFAULT);
    name.resize(static_cast<std::size_t>(n));
    names.push_back(std::move(name));
  }
  return names;
}

void set_attribute(hid_t loc, const std::string& name, double value) {
  Handle a = scalar_attribute(loc, name, H5T_IEEE_F64LE);
  check(H5Awrite(a.get(), H5T_NATIVE_DOUBLE, &value), "write attribute " + name);
}
void set_attribute(hid_t loc, const std::string& name, std::int64_t value) {
  Handle a = scalar_attribute(loc, name, H5T_STD_I64LE);
  check(H5Awrite(a.get(), H5T_NATIVE_INT64, &value), "write attribute " + name);
}
void set_attribute(hid_t loc, const std::string& name, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.get(), std::max<std::size_t>(1, value.size()));
  H5Tset_strpad(type.get(), H5T_STR_NULLPAD);
  Handle a = scalar_attribute(loc, name, type.get());
  check(H5Awrite(a.get(), type.get(), value.data()), "write attribute " + name);
}

double read_double_attribute(hid_t loc, const std::string& name) {
  const Handle a = scalar_to_read(loc, name, H5T_NO_CLASS);
  double v = 0;
  check(H5Aread(a.get(), H5T_NATIVE_DOUBLE, &v), "read attribute " + name);
  return v;
}
std::int64_t read_int_attribute(hid_t loc, const std::string& name) {
  const Handle a = scalar_to_read(loc, name, H5T_INTEGER);
  std::int64_t v = 0;
  check(H5Aread(a.get(), H5T_NATIVE_INT64, &v), "read attribute " + name);
  return v;
}

std::string read_string_attribute(hid_t loc, const std::string& name) {
  Handle a(check_id(H5Aopen(loc, name.c_str(), H5P_DEFAULT), "open attribute " + name));
  Handle type(check_id(H5Aget_type(a.get()), "type of attribute " + name));
  Handle space(check_id(H5Aget_space(a.get()), "dataspace of attribute " + name));
  // One fixed-length string, no longer than the file: a variable-length one would be read
  // as a pointer, and a damaged length must not size the allocation.
  const std::size_t size = H5Tget_size(type.get());
  if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) != 0 ||
      H5Sget_simple_extent_npoints(space.get()) != 1 || size == 0 || size > size_of_file(loc))
    throw std::runtime_error("attribute " + name + " is not a fixed-length string");
  std::string v(size, '\0');
  check(H5Aread(a.get(), type.get(), v.data()), "read attribute " + name);
  return v.substr(0, v.find('\0'));
}

void write_array(hid_t loc, const std::string& name, std::span<const double> v) {
  write_1d(loc, name, v, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
}
void write_array(hid_t loc, const std::string& name, std::span<const std::uint32_t> v) {
  write_1d(loc, name, v, H5T_STD_U32LE, H5T_NATIVE_UINT32);
}
void write_array(hid_t loc, const std::string& name, std::span<const std::uint8_t> v) {
  write_1d(loc, name, v, H5T_STD_U8LE, H5T_NATIVE_UINT8);
}
std::vector<double> read_doubles(hid_t loc, const std::string& name) { return read_1d<double>(loc, name, H5T_NATIVE_DOUBLE); }
std::vector<std::uint32_t> read_uint32s(hid_t loc, const std::string& name) {
  return read_1d<std::uint32_t>(loc, name, H5T_NATIVE_UINT32);
}

void write_array(hid_t loc, const std::string& name, std::span<const std::uint64_t> v) {
  write_1d(loc, name, v, H5T_STD_U64LE, H5T_NATIVE_UINT64);
}
std::vector<std::uint64_t> read_uint64s(hid_t loc, const std::string& name) {
  return read_1d<std::uint64_t>(loc, name, H5T_NATIVE_UINT64);
}
std::vector<std::uint8_t> read_uint8s(hid_t loc, const std::string& name) {
  return read_1d<std::uint8_t>(loc, name, H5T_NATIVE_UINT8);
}

Rows read_double_rows(hid_t loc, const std::string& name) {
  Handle set(check_id(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), "open dataset " + name));
  Handle space(check_id(H5Dget_space(set.get()), "dataspace of " + name));
  if (H5Sget_simple_extent_type(space.get()) != H5S_SIMPLE || H5Sget_simple_extent_ndims(space.get()) != 2)
    throw std::runtime_error("dataset " + name + " is not 2D");
  hsize_t dims[2] = {0, 0};
  check(H5Sget_simple_extent_dims(space.get(), dims, nullptr), "extent of " + name);
  Handle type(check_id(H5Dget_type(set.get()), "type of " + name));
  if (H5Tget_class(type.get()) != H5T_FLOAT)
    throw std::runtime_error("dataset " + name + " does not hold floating-point numbers");
  if (dims[1] != 0 && dims[0] > std::numeric_limits<std::size_t>::max() / 8 / dims[1])
    throw std::runtime_error("dataset " + name + " claims more values than memory holds");
  check_fits_in_memory(name, double(dims[0]) * double(dims[1]) * sizeof(double));
  Rows out{std::size_t(dims[0]), std::size_t(dims[1]), {}};
  out.values.resize(out.rows * out.width);
  if (!out.values.empty())
    check(H5Dread(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.values.data()), "read " + name);
  return out;
}

std::size_t length(hid_t loc, const std::string& name) {
  Handle set(check_id(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), "open dataset " + name));
  Handle type(check_id(H5Dget_type(set.get()), "type of " + name));
  const H5T_class_t c = H5Tget_class(type.get());
  if (c != H5T_FLOAT && c != H5T_INTEGER) throw std::runtime_error("dataset " + name + " does not hold numbers");
  return checked_length(set.get(), name, c, true);
}
std::vector<double> read_doubles(hid_t loc, const std::string& name, std::size_t count) {
  return read_1d<double>(loc, name, H5T_NATIVE_DOUBLE, count);
}
std::vector<std::uint32_t> read_uint32s(hid_t loc, const std::string& name, std::size_t count) {
  return read_1d<std::uint32_t>(loc, name, H5T_NATIVE_UINT32, count);
}
std::vector<std::uint8_t> read_uint8s(hid_t loc, const std::string& name, std::size_t count) {
  return read_1d<std::uint8_t>(loc, name, H5T_NATIVE_UINT8, count);
}
std::vector<std::uint64_t> read_uint64s(hid_t loc, const std::string& name, std::size_t count) {
  return read_1d<std::uint64_t>(loc, name, H5T_NATIVE_UINT64, count);
}
bool exists(hid_t loc, const std::string& name) { return H5Lexists(loc, name.c_str(), H5P_DEFAULT) > 0; }
std::vector<std::pair<std::string, int>> datasets(hid_t loc) {
  std::vector<std::pair<std::string, int>> found;
  const auto visit = [](hid_t object, const char* name, const H5O_info_t* info, void* data) -> herr_t {
    if (info->type != H5O_TYPE_DATASET) return 0;
    Handle set(H5Dopen2(object, name, H5P_DEFAULT));
    Handle space(H5Dget_space(set.get()));
    static_cast<std::vector<std::pair<std::string, int>>*>(data)->emplace_back(
        std::string("/") + name, H5Sget_simple_extent_ndims(space.get()));
    return 0;
  };
  check(H5Ovisit2(loc, H5_INDEX_NAME, H5_ITER_INC, visit, &found, H5O_INFO_BASIC), "list the datasets");
  return found;
}

bool has_attribute(hid_t loc, const std::string& name) { return H5Aexists(loc, name.c_str()) > 0; }
void remove(hid_t loc, const std::string& name) { check(H5Ldelete(loc, name.c_str(), H5P_DEFAULT), "delete " + name); }

AppendableDataset::AppendableDataset(hid_t loc, const std::string& name, std::size_t width, std::size_t chunk_rows,
                                     bool compress)
    : width_(width) {
  const int rank = width == 0 ? 1 : 2;
  const hsize_t dims[2] = {0, width};
  const hsize_t max_dims[2] = {H5S_UNLIMITED, width};
  const hsize_t chunk[2] = {std::max<std::size_t>(1, chunk_rows), std::max<std::size_t>(1, width)};
  Handle space(check_id(H5Screate_simple(rank, dims, max_dims), "dataspace"));
  Handle props(H5Pcreate(H5P_DATASET_CREATE));
  check(H5Pset_chunk(props.get(), rank, chunk), "chunk " + name);
  if (compress) {
    H5Pset_shuffle(props.get());
    H5Pset_deflate(props.get(), 4);
  }
  set_ = Handle(check_id(H5Dcreate2(loc, name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, props.get(), H5P_DEFAULT),
                         "create dataset " + name));
}

AppendableDataset AppendableDataset::reopen(hid_t loc, const std::string& name) {
  AppendableDataset d;
  d.set_ = Handle(check_id(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), "open dataset " + name));
  Handle space(H5Dget_space(d.set_.get()));
  hsize_t dims[2] = {0, 0};
  const int rank = H5Sget_simple_extent_dims(space.get(), dims, nullptr);
  d.rows_ = dims[0];
  d.width_ = rank == 2 ? dims[1] : 0;
  return d;
}

void AppendableDataset::append(std::span<const double> row) {
  const std::size_t w = std::max<std::size_t>(1, width_);
  if (row.size() != w) throw std::logic_error("row of wrong width");
  const hsize_t new_dims[2] = {rows_ + 1, width_};
  check(H5Dset_extent(set_.get(), new_dims), "extend");
  Handle file_space(H5Dget_space(set_.get()));
  const hsize_t start[2] = {rows_, 0};
  const hsize_t count[2] = {1, width_};
  check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr), "select");
  const hsize_t mem_dims[1] = {w};
  Handle mem_space(H5Screate_simple(1, mem_dims, nullptr));
  check(H5Dwrite(set_.get(), H5T_NATIVE_DOUBLE, mem_space.get(), file_space.get(), H5P_DEFAULT, row.data()), "append");
  ++rows_;
}

void AppendableDataset::truncate(std::size_t rows) {
  const hsize_t dims[2] = {rows, width_};
  check(H5Dset_extent(set_.get(), dims), "truncate");
  rows_ = rows;
}

}  // namespace shaker::h5
