#include "io/h5_file.hpp"

#include <hdf5.h>

#include <filesystem>
#include <algorithm>
#include <cstring>

#include "core/error.hpp"

namespace tagalong::h5 {
namespace {

// HDF5 prints its error stack to stderr by default; we report our own. The
// setting is per thread in a thread-safe HDF5 (Debian's): a static one
// silenced the main thread only, and ablate's workers printed eleven lines
// of stack for every bad log. So every thread that opens or creates a file
// turns it off for itself, once.
void quiet_this_thread() {
  thread_local const bool quiet = H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr) >= 0;
  (void)quiet;
}

hid_t native(Type t) {
  switch (t) {
    case Type::U8: return H5T_NATIVE_UINT8;
    case Type::I8: return H5T_NATIVE_INT8;
    case Type::I16: return H5T_NATIVE_INT16;
    case Type::I32: return H5T_NATIVE_INT32;
    case Type::I64: return H5T_NATIVE_INT64;
    case Type::U32: return H5T_NATIVE_UINT32;
    case Type::U64: return H5T_NATIVE_UINT64;
    case Type::F32: return H5T_NATIVE_FLOAT;
    case Type::F64: return H5T_NATIVE_DOUBLE;
  }
  return H5T_NATIVE_UINT8;
}

// Attributes, dataspaces, property lists and types are not objects for
// H5Oclose; give each its own closer.
struct Space {
  hid_t id;
  explicit Space(hid_t i) : id(i) {}
  ~Space() { if (id >= 0) H5Sclose(id); }
  operator hid_t() const { return id; }
};
struct Plist {
  hid_t id;
  explicit Plist(hid_t i) : id(i) {}
  ~Plist() { if (id >= 0) H5Pclose(id); }
  operator hid_t() const { return id; }
};
struct Attr {
  hid_t id;
  explicit Attr(hid_t i) : id(i) {}
  ~Attr() { if (id >= 0) H5Aclose(id); }
  operator hid_t() const { return id; }
};
struct Dtype {
  hid_t id;
  explicit Dtype(hid_t i) : id(i) {}
  ~Dtype() { if (id >= 0) H5Tclose(id); }
  operator hid_t() const { return id; }
};
struct Obj {
  hid_t id;
  explicit Obj(hid_t i) : id(i) {}
  ~Obj() { if (id >= 0) H5Oclose(id); }
  operator hid_t() const { return id; }
};

}  // namespace

File::File(std::int64_t id, std::string path, bool writable) : id_(id), path_(std::move(path)), writable_(writable) {}
File::File(File&& o) noexcept : id_(o.id_), path_(std::move(o.path_)), writable_(o.writable_) { o.id_ = -1; }
File& File::operator=(File&& o) noexcept {
  if (this != &o) {
    if (id_ >= 0) H5Fclose(id_);
    id_ = o.id_;
    path_ = std::move(o.path_);
    writable_ = o.writable_;
    o.id_ = -1;
  }
  return *this;
}
File::~File() {
  if (id_ >= 0) H5Fclose(id_);
}

void File::fail(const std::string& field, const std::string& what) const {
  if (writable_) throw RuntimeError(path_ + ": " + field + ": " + what);
  throw InputError(path_, field, what);
}

File File::open(const std::string& path) {
  quiet_this_thread();
  if (!std::filesystem::exists(path)) throw InputError(path, "", "file not found");
  if (H5Fis_hdf5(path.c_str()) <= 0) throw InputError(path, "", "not an HDF5 file (or its header is damaged)");
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) throw InputError(path, "", "cannot open HDF5 file (truncated or corrupt?)");
  return File(id, path, false);
}

File File::create(const std::string& path) {
  quiet_this_thread();
  const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (id < 0) throw RuntimeError(path + ": cannot create HDF5 file");
  return File(id, path, true);
}

bool File::exists(const std::string& object) const {
  if (object == "/") return true;
  // Check each path component so that a missing parent is not an error.
  std::string partial;
  std::size_t pos = 0;
  while (pos != std::string::npos) {
    const std::size_t next = object.find('/', pos + 1);
    partial = object.substr(0, next);
    if (!partial.empty() && partial != "/") {
      if (H5Lexists(id_, partial.c_str(), H5P_DEFAULT) <= 0) return false;
    }
    pos = next;
  }
  return true;
}

void File::create_group(const std::string& group) {
  if (exists(group)) return;
  Plist lcpl(H5Pcreate(H5P_LINK_CREATE));
  H5Pset_create_intermediate_group(lcpl, 1);
  // No creation/modification times in object headers: the same content must
  // give byte-identical files (the simulator's seeded datasets rely on it).
  Plist gcpl(H5Pcreate(H5P_GROUP_CREATE));
  H5Pset_obj_track_times(gcpl, 0);
  const hid_t g = H5Gcreate2(id_, group.c_str(), lcpl, gcpl, H5P_DEFAULT);
  if (g < 0) fail(group, "cannot create group");
  H5Gclose(g);
}

void File::write_raw(const std::string& name, Type t, const void* data, const std::vector<std::uint64_t>& dims,
                     const WriteOptions& opt) {
  std::vector<hsize_t> hd(dims.begin(), dims.end());
  Space space(H5Screate_simple(int(hd.size()), hd.data(), nullptr));
  Plist lcpl(H5Pcreate(H5P_LINK_CREATE));
  H5Pset_create_intermediate_group(lcpl, 1);
  Plist dcpl(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_obj_track_times(dcpl, 0);  // byte-identical files for identical content
  std::uint64_t total = 1;
  for (auto d : dims) total *= d;
  if ((!opt.chunk.empty() || opt.deflate_level > 0) && total > 0) {
    std::vector<hsize_t> ch;
    if (!opt.chunk.empty()) {
      ch.assign(opt.chunk.begin(), opt.chunk.end());
    } else {
      ch = hd;  // ~64k elements per chunk along the first dimension
      std::uint64_t per_row = 1;
      for (std::size_t i = 1; i < hd.size(); ++i) per_row *= hd[i];
      ch[0] = std::max<hsize_t>(1, std::min<hsize_t>(hd[0], 65536 / std::max<std::uint64_t>(1, per_row)));
    }
    for (std::size_t i = 0; i < ch.size() && i < hd.size(); ++i) ch[i] = std::max<hsize_t>(1, std::min(ch[i], hd[i]));
    H5Pset_chunk(dcpl, int(ch.size()), ch.data());
    if (opt.shuffle) H5Pset_shuffle(dcpl);
    if (opt.deflate_level > 0) H5Pset_deflate(dcpl, unsigned(opt.deflate_level));
  }
  Obj ds(H5Dcreate2(id_, name.c_str(), native(t), space, lcpl, dcpl, H5P_DEFAULT));
  if (ds < 0) fail(name, "cannot create dataset (exists already?)");
  if (total > 0 && H5Dwrite(ds, native(t), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    fail(name, "cannot write dataset");
}

std::vector<std::uint64_t> File::shape(const std::string& name) const {
  if (!exists(name)) fail(name, "missing dataset");
  Obj ds(H5Dopen2(id_, name.c_str(), H5P_DEFAULT));
  if (ds < 0) fail(name, "cannot open dataset");
  Space sp(H5Dget_space(ds));
  const int nd = H5Sget_simple_extent_ndims(sp);
  if (nd < 0) fail(name, "cannot read dataset shape");
  std::vector<hsize_t> d(static_cast<std::size_t>(nd));
  H5Sget_simple_extent_dims(sp, d.data(), nullptr);
  return {d.begin(), d.end()};
}

void File::read_raw(const std::string& name, Type t, void* out, std::uint64_t row0, std::uint64_t nrows) const {
  if (!exists(name)) fail(name, "missing dataset");
  Obj ds(H5Dopen2(id_, name.c_str(), H5P_DEFAULT));
  if (ds < 0) fail(name, "cannot open dataset");
  Space fs(H5Dget_space(ds));
  const int nd = H5Sget_simple_extent_ndims(fs);
  std::vector<hsize_t> dims(std::size_t(std::max(nd, 0)));
  H5Sget_simple_extent_dims(fs, dims.data(), nullptr);
  hsize_t total = 1;
  for (auto d : dims) total *= d;
  herr_t st;
  if (nrows == 0 && row0 == 0) {
    if (total == 0) return;
    st = H5Dread(ds, native(t), H5S_ALL, H5S_ALL, H5P_DEFAULT, out);
  } else {
    if (dims.empty() || row0 + nrows > dims[0])
      fail(name, "rows " + std::to_string(row0) + "+" + std::to_string(nrows) + " out of range");
    std::vector<hsize_t> start(dims.size(), 0), count = dims;
    start[0] = row0;
    count[0] = nrows;
    H5Sselect_hyperslab(fs, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
    Space ms(H5Screate_simple(int(count.size()), count.data(), nullptr));
    st = H5Dread(ds, native(t), ms, fs, H5P_DEFAULT, out);
  }
  if (st < 0) fail(name, "cannot read dataset (truncated or corrupt file?)");
}

namespace {
hid_t open_object(hid_t file, const std::string& object) { return H5Oopen(file, object.c_str(), H5P_DEFAULT); }
}  // namespace

#define TAGALONG_H5_ATTR_OBJ(obj_var)                                \
  if (!exists(object)) fail(object, "missing group or dataset");     \
  Obj obj_var(open_object(id_, object));                              \
  if (obj_var < 0) fail(object, "cannot open");

void File::set_attr(const std::string& object, const std::string& name, double v) {
  set_attr(object, name, std::vector<double>{v});
}
void File::set_attr(const std::string& object, const std::string& name, std::int64_t v) {
  TAGALONG_H5_ATTR_OBJ(o)
  if (H5Aexists(o, name.c_str()) > 0) H5Adelete(o, name.c_str());
  Space sp(H5Screate(H5S_SCALAR));
  Attr a(H5Acreate2(o, name.c_str(), H5T_NATIVE_INT64, sp, H5P_DEFAULT, H5P_DEFAULT));
  if (a < 0 || H5Awrite(a, H5T_NATIVE_INT64, &v) < 0) fail(object + "@" + name, "cannot write attribute");
}
void File::set_attr(const std::string& object, const std::string& name, const std::string& v) {
  TAGALONG_H5_ATTR_OBJ(o)
  if (H5Aexists(o, name.c_str()) > 0) H5Adelete(o, name.c_str());
  Dtype st(H5Tcopy(H5T_C_S1));
  H5Tset_size(st, std::max<std::size_t>(1, v.size()));
  H5Tset_strpad(st, H5T_STR_NULLPAD);
  Space sp(H5Screate(H5S_SCALAR));
  Attr a(H5Acreate2(o, name.c_str(), st, sp, H5P_DEFAULT, H5P_DEFAULT));
  std::string buf = v.empty() ? std::string(1, '\0') : v;
  if (a < 0 || H5Awrite(a, st, buf.data()) < 0) fail(object + "@" + name, "cannot write attribute");
}
void File::set_attr(const std::string& object, const std::string& name, const std::vector<double>& v) {
  TAGALONG_H5_ATTR_OBJ(o)
  if (H5Aexists(o, name.c_str()) > 0) H5Adelete(o, name.c_str());
  hsize_t n = v.size();
  Space sp(v.size() == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr));
  Attr a(H5Acreate2(o, name.c_str(), H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT));
  if (a < 0 || (n > 0 && H5Awrite(a, H5T_NATIVE_DOUBLE, v.data()) < 0))
    fail(object + "@" + name, "cannot write attribute");
}

bool File::has_attr(const std::string& object, const std::string& name) const {
  if (!exists(object)) return false;
  Obj o(open_object(id_, object));
  return o >= 0 && H5Aexists(o, name.c_str()) > 0;
}

std::vector<double> File::attr_doubles(const std::string& object, const std::string& name) const {
  TAGALONG_H5_ATTR_OBJ(o)
  if (H5Aexists(o, name.c_str()) <= 0) fail(object + "@" + name, "missing attribute");
  Attr a(H5Aopen(o, name.c_str(), H5P_DEFAULT));
  Space sp(H5Aget_space(a));
  const hssize_t n = H5Sget_simple_extent_npoints(sp);
  Dtype t(H5Aget_type(a));
  if (H5Tget_class(t) != H5T_FLOAT && H5Tget_class(t) != H5T_INTEGER)
    fail(object + "@" + name, "attribute is not numeric");
  std::vector<double> out(std::size_t(std::max<hssize_t>(n, 0)));
  if (!out.empty() && H5Aread(a, H5T_NATIVE_DOUBLE, out.data()) < 0) fail(object + "@" + name, "cannot read attribute");
  return out;
}
double File::attr_double(const std::string& object, const std::string& name) const {
  const auto v = attr_doubles(object, name);
  if (v.size() != 1) fail(object + "@" + name, "expected one number, found " + std::to_string(v.size()));
  return v[0];
}
std::int64_t File::attr_int(const std::string& object, const std::string& name) const {
  TAGALONG_H5_ATTR_OBJ(o)
  if (H5Aexists(o, name.c_str()) <= 0) fail(object + "@" + name, "missing attribute");
  Attr a(H5Aopen(o, name.c_str(), H5P_DEFAULT));
  Dtype t(H5Aget_type(a));
  if (H5Tget_class(t) != H5T_INTEGER) fail(object + "@" + name, "attribute is not an integer");
  std::int64_t v = 0;
  if (H5Aread(a, H5T_NATIVE_INT64, &v) < 0) fail(object + "@" + name, "cannot read attribute");
  return v;
}
std::string File::attr_string(const std::string& object, const std::string& name) const {
  TAGALONG_H5_ATTR_OBJ(o)
  if (H5Aexists(o, name.c_str()) <= 0) fail(object + "@" + name, "missing attribute");
  Attr a(H5Aopen(o, name.c_str(), H5P_DEFAULT));
  Dtype t(H5Aget_type(a));
  if (H5Tget_class(t) != H5T_STRING) fail(object + "@" + name, "attribute is not a string");
  if (H5Tis_variable_str(t) > 0) {
    char* s = nullptr;
    Dtype mem(H5Tcopy(H5T_C_S1));
    H5Tset_size(mem, H5T_VARIABLE);
    if (H5Aread(a, mem, &s) < 0) fail(object + "@" + name, "cannot read attribute");
    std::string out = s ? s : "";
    H5free_memory(s);
    return out;
  }
  const std::size_t n = H5Tget_size(t);
  std::string buf(n, '\0');
  if (H5Aread(a, t, buf.data()) < 0) fail(object + "@" + name, "cannot read attribute");
  buf.resize(std::strlen(buf.c_str()));
  return buf;
}

std::vector<std::string> File::list(const std::string& group) const {
  std::vector<std::string> out;
  if (!exists(group)) return out;
  H5G_info_t info;
  const hid_t g = H5Gopen2(id_, group.c_str(), H5P_DEFAULT);
  if (g < 0) return out;
  if (H5Gget_info(g, &info) >= 0) {
    for (hsize_t i = 0; i < info.nlinks; ++i) {
      const ssize_t n = H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
      if (n < 0) continue;
      std::string name(std::size_t(n) + 1, '\0');
      H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size(), H5P_DEFAULT);
      name.resize(std::size_t(n));
      out.push_back(name);
    }
  }
  H5Gclose(g);
  return out;
}

}  // namespace tagalong::h5
