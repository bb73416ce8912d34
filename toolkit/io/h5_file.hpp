#pragma once
// A small RAII layer over the HDF5 C API, shared by the log and model files.
// It hides HDF5's headers from the rest of the toolkit. Every failure becomes
// an InputError (reading) or RuntimeError (writing) that names the file and
// the dataset or attribute.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace tagalong::h5 {

enum class Type { U8, I8, I16, I32, I64, U32, U64, F32, F64 };

template <typename T> constexpr Type type_of();
template <> constexpr Type type_of<std::uint8_t>() { return Type::U8; }
template <> constexpr Type type_of<std::int8_t>() { return Type::I8; }
template <> constexpr Type type_of<std::int16_t>() { return Type::I16; }
template <> constexpr Type type_of<std::int32_t>() { return Type::I32; }
template <> constexpr Type type_of<std::int64_t>() { return Type::I64; }
template <> constexpr Type type_of<std::uint32_t>() { return Type::U32; }
template <> constexpr Type type_of<std::uint64_t>() { return Type::U64; }
template <> constexpr Type type_of<float>() { return Type::F32; }
template <> constexpr Type type_of<double>() { return Type::F64; }

struct WriteOptions {
  std::vector<std::uint64_t> chunk;  // empty: contiguous (or chosen automatically when compressing)
  int deflate_level = 0;             // 0 = none; 1-9 gzip
  bool shuffle = false;
};

class File {
 public:
  // Opens for reading; InputError if missing, not HDF5, truncated or corrupt.
  static File open(const std::string& path);
  // Creates (truncating) for writing.
  static File create(const std::string& path);
  File(File&&) noexcept;
  File& operator=(File&&) noexcept;
  ~File();

  const std::string& path() const { return path_; }
  bool exists(const std::string& object) const;  // dataset or group, e.g. "/scan/ranges"
  void create_group(const std::string& group);

  // Datasets: `dims` gives the shape, data is row-major.
  template <typename T>
  void write(const std::string& name, const std::vector<T>& data, const std::vector<std::uint64_t>& dims,
             const WriteOptions& opt = {}) {
    write_raw(name, type_of<T>(), data.data(), dims, opt);
  }
  template <typename T>
  void write(const std::string& name, const std::vector<T>& data, const WriteOptions& opt = {}) {
    write_raw(name, type_of<T>(), data.data(), {std::uint64_t(data.size())}, opt);
  }
  std::vector<std::uint64_t> shape(const std::string& name) const;
  // Whole dataset, converted to T; InputError if absent.
  template <typename T>
  std::vector<T> read(const std::string& name) const {
    std::vector<std::uint64_t> dims = shape(name);
    std::uint64_t n = 1;
    for (auto d : dims) n *= d;
    std::vector<T> out(n);
    read_raw(name, type_of<T>(), out.data(), 0, 0);
    return out;
  }
  // Rows [row0, row0+nrows) along the first dimension (random access).
  template <typename T>
  std::vector<T> read_rows(const std::string& name, std::uint64_t row0, std::uint64_t nrows) const {
    std::vector<std::uint64_t> dims = shape(name);
    std::uint64_t per_row = 1;
    for (std::size_t i = 1; i < dims.size(); ++i) per_row *= dims[i];
    std::vector<T> out(nrows * per_row);
    read_raw(name, type_of<T>(), out.data(), row0, nrows);
    return out;
  }

  // Same, into `out` (resized; its storage reused across calls, so a
  // streaming reader does not allocate per block).
  template <typename T>
  void read_rows_into(const std::string& name, std::uint64_t row0, std::uint64_t nrows, std::vector<T>& out) const {
    std::vector<std::uint64_t> dims = shape(name);
    std::uint64_t per_row = 1;
    for (std::size_t i = 1; i < dims.size(); ++i) per_row *= dims[i];
    out.resize(nrows * per_row);
    if (nrows > 0) read_raw(name, type_of<T>(), out.data(), row0, nrows);
  }

  // Attributes on a group or dataset ("/" for the root).
  void set_attr(const std::string& object, const std::string& name, double v);
  void set_attr(const std::string& object, const std::string& name, std::int64_t v);
  void set_attr(const std::string& object, const std::string& name, const std::string& v);
  void set_attr(const std::string& object, const std::string& name, const std::vector<double>& v);
  bool has_attr(const std::string& object, const std::string& name) const;
  double attr_double(const std::string& object, const std::string& name) const;
  std::int64_t attr_int(const std::string& object, const std::string& name) const;
  std::string attr_string(const std::string& object, const std::string& name) const;
  std::vector<double> attr_doubles(const std::string& object, const std::string& name) const;

  // Names of the members of a group.
  std::vector<std::string> list(const std::string& group) const;

 private:
  File(std::int64_t id, std::string path, bool writable);
  void write_raw(const std::string& name, Type t, const void* data, const std::vector<std::uint64_t>& dims,
                 const WriteOptions& opt);
  void read_raw(const std::string& name, Type t, void* out, std::uint64_t row0, std::uint64_t nrows) const;
  [[noreturn]] void fail(const std::string& field, const std::string& what) const;
  std::int64_t id_ = -1;
  std::string path_;
  bool writable_ = false;
};

}  // namespace tagalong::h5
