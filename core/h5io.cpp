#include "core/h5io.hpp"

#include <stdexcept>

namespace sg::h5 {

// Out of line: GCC 12 inlines InputError's message building into every
// throw and warns (-Wrestrict) about a path it cannot take.
[[noreturn]] [[gnu::noinline]] void fail(const std::string& file, const std::string& key, const std::string& what) {
  throw InputError(file, 0, key, what);
}

namespace {
void check(herr_t e, const char* what) {
  if (e < 0) throw std::runtime_error(std::string("HDF5: cannot write ") + what);
}

hid_t untimed(hid_t plist_class) {
  hid_t q = H5Pcreate(plist_class);
  H5Pset_obj_track_times(q, false);
  return q;
}
hid_t dataset_plist() {
  static hid_t p = untimed(H5P_DATASET_CREATE);
  return p;
}
hid_t group_plist() {
  static hid_t p = untimed(H5P_GROUP_CREATE);
  return p;
}

// Opens loc/path if every link on the way exists (H5Dopen2 on a missing
// link is an error the caller could not name).
hid_t open_dataset(hid_t loc, const std::string& path, const std::string& file) {
  for (std::size_t k = path.find('/'); ; k = path.find('/', k + 1)) {
    const std::string part = path.substr(0, k);
    if (H5Lexists(loc, part.c_str(), H5P_DEFAULT) <= 0) fail(file, path, "missing dataset");
    if (k == std::string::npos) break;
  }
  const hid_t set = H5Dopen2(loc, path.c_str(), H5P_DEFAULT);
  if (set < 0) fail(file, path, "not a dataset");
  return set;
}
}  // namespace

MemoryFile::MemoryFile(hid_t fcpl) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // failures are reported once, by the caller
  // Each file its own name: HDF5 refuses to create a file it has open.
  static long count = 0;
  const std::string name = "softgrain-memory-" + std::to_string(++count);
  Id fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  H5Pset_fapl_core(fapl, std::size_t(1) << 20, false);  // grows by 1 MiB, never touches disk
  id_ = H5Fcreate(name.c_str(), H5F_ACC_TRUNC, fcpl, fapl);
  if (id_ < 0) throw std::runtime_error("HDF5: cannot create a file in memory");
}

MemoryFile::~MemoryFile() {
  if (id_ >= 0) H5Fclose(id_);
}

std::string MemoryFile::image() {
  if (H5Fflush(id_, H5F_SCOPE_GLOBAL) < 0) throw std::runtime_error("HDF5: cannot flush a file in memory");
  // The image starts at the superblock: a user block goes in front of it,
  // zeroed, as on a file HDF5 writes itself.
  hsize_t user_block = 0;
  {
    Id fcpl(H5Fget_create_plist(id_), H5Pclose);
    if (fcpl < 0 || H5Pget_userblock(fcpl, &user_block) < 0) throw std::runtime_error("HDF5: cannot read the user block size");
  }
  const ssize_t n = H5Fget_file_image(id_, nullptr, 0);
  std::string bytes(static_cast<std::size_t>(user_block) + (n > 0 ? static_cast<std::size_t>(n) : 0), '\0');
  if (n <= 0 || H5Fget_file_image(id_, bytes.data() + user_block, static_cast<std::size_t>(n)) != n)
    throw std::runtime_error("HDF5: cannot take the image of a file in memory");
  H5Fclose(id_);
  id_ = -1;
  return bytes;
}

hid_t create_group(hid_t loc, const char* name) {
  const hid_t g = H5Gcreate2(loc, name, H5P_DEFAULT, group_plist(), H5P_DEFAULT);
  if (g < 0) throw std::runtime_error(std::string("HDF5: cannot create group ") + name);
  return g;
}

template <class T> void put(hid_t loc, const char* name, const std::vector<T>& v, hsize_t cols) {
  hsize_t dims[2] = {cols > 1 ? v.size() / cols : v.size(), cols};
  Id space(H5Screate_simple(cols > 1 ? 2 : 1, dims, nullptr), H5Sclose);
  Id set(H5Dcreate2(loc, name, type<T>(), space, H5P_DEFAULT, dataset_plist(), H5P_DEFAULT), H5Dclose);
  if (set < 0) throw std::runtime_error(std::string("HDF5: cannot create ") + name);
  if (!v.empty()) check(H5Dwrite(set, type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), name);
}
template void put<double>(hid_t, const char*, const std::vector<double>&, hsize_t);
template void put<std::int32_t>(hid_t, const char*, const std::vector<std::int32_t>&, hsize_t);
template void put<std::int64_t>(hid_t, const char*, const std::vector<std::int64_t>&, hsize_t);
template void put<std::uint8_t>(hid_t, const char*, const std::vector<std::uint8_t>&, hsize_t);

void put_xy(hid_t loc, const char* name, const std::vector<Vec2>& v) {
  std::vector<double> flat;
  flat.reserve(2 * v.size());
  for (const Vec2& p : v) flat.push_back(p.x()), flat.push_back(p.y());
  put(loc, name, flat, 2);
}

void put_text(hid_t loc, const char* name, const std::string& s) {
  put(loc, name, std::vector<std::uint8_t>(s.begin(), s.end()));
}

template <class T> void attr(hid_t loc, const char* name, T value) {
  Id space(H5Screate(H5S_SCALAR), H5Sclose);
  Id a(H5Acreate2(loc, name, type<T>(), space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  check(H5Awrite(a, type<T>(), &value), name);
}
template void attr<double>(hid_t, const char*, double);
template void attr<std::int32_t>(hid_t, const char*, std::int32_t);
template void attr<std::int64_t>(hid_t, const char*, std::int64_t);
template void attr<std::uint64_t>(hid_t, const char*, std::uint64_t);

void attr_str(hid_t loc, const char* name, const std::string& s) {
  Id t(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(t, s.size() + 1);
  Id space(H5Screate(H5S_SCALAR), H5Sclose);
  Id a(H5Acreate2(loc, name, t, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  check(H5Awrite(a, t, s.c_str()), name);
}

template <class T>
std::vector<T> get(hid_t loc, const std::string& path, const std::string& file, long rows, int cols) {
  Id set(open_dataset(loc, path, file), H5Dclose);
  Id space(H5Dget_space(set), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank != (cols > 1 ? 2 : 1)) fail(file, path, "unexpected rank " + std::to_string(rank));
  hsize_t dims[2] = {0, 1};
  H5Sget_simple_extent_dims(space, dims, nullptr);
  if (cols > 1 && dims[1] != static_cast<hsize_t>(cols))
    fail(file, path, "expected " + std::to_string(cols) + " columns");
  if (rows >= 0 && dims[0] != static_cast<hsize_t>(rows))
    fail(file, path, std::to_string(dims[0]) + " rows, expected " + std::to_string(rows));
  // The bytes must be in the file before we make room for them.
  Id ftype(H5Dget_type(set), H5Tclose);
  const hsize_t stored = H5Dget_storage_size(set);
  const hsize_t count = dims[0] * dims[1];
  if (dims[0] > (hsize_t(1) << 40) || count * H5Tget_size(ftype) > stored)
    fail(file, path, "truncated (" + std::to_string(stored) + " bytes stored)");
  std::vector<T> v(count);
  if (!v.empty() && H5Dread(set, type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    fail(file, path, "cannot read (truncated or wrong type)");
  return v;
}
template std::vector<double> get<double>(hid_t, const std::string&, const std::string&, long, int);
template std::vector<std::int32_t> get<std::int32_t>(hid_t, const std::string&, const std::string&, long, int);
template std::vector<std::int64_t> get<std::int64_t>(hid_t, const std::string&, const std::string&, long, int);
template std::vector<std::uint8_t> get<std::uint8_t>(hid_t, const std::string&, const std::string&, long, int);

std::vector<Vec2> get_xy(hid_t loc, const std::string& path, const std::string& file, long rows) {
  const std::vector<double> f = get<double>(loc, path, file, rows, 2);
  std::vector<Vec2> v(f.size() / 2);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = Vec2(f[2 * i], f[2 * i + 1]);
  return v;
}

std::string get_text(hid_t loc, const std::string& path, const std::string& file) {
  const std::vector<std::uint8_t> b = get<std::uint8_t>(loc, path, file, -1);
  return std::string(b.begin(), b.end());
}

template <class T> T get_attr(hid_t loc, const char* name, const std::string& file) {
  if (H5Aexists(loc, name) <= 0) fail(file, name, "missing attribute");
  Id a(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose);
  Id space(H5Aget_space(a), H5Sclose);
  if (H5Sget_simple_extent_npoints(space) != 1) fail(file, name, "not a scalar");
  T v{};
  if (H5Aread(a, type<T>(), &v) < 0) fail(file, name, "cannot read");
  return v;
}
template double get_attr<double>(hid_t, const char*, const std::string&);
template std::int32_t get_attr<std::int32_t>(hid_t, const char*, const std::string&);
template std::int64_t get_attr<std::int64_t>(hid_t, const char*, const std::string&);
template std::uint64_t get_attr<std::uint64_t>(hid_t, const char*, const std::string&);

std::string get_attr_str(hid_t loc, const char* name, const std::string& file) {
  if (H5Aexists(loc, name) <= 0) fail(file, name, "missing attribute");
  Id a(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose);
  Id ft(H5Aget_type(a), H5Tclose);
  if (H5Tget_class(ft) != H5T_STRING || H5Tis_variable_str(ft) > 0)
    fail(file, name, "not a fixed-length string");
  const std::size_t n = H5Tget_size(ft);
  if (n == 0 || n > 4096) fail(file, name, "string of unexpected length");
  Id mt(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(mt, n);
  std::string s(n, '\0');
  if (H5Aread(a, mt, s.data()) < 0) fail(file, name, "cannot read");
  s.resize(s.find('\0') == std::string::npos ? n : s.find('\0'));
  return s;
}

}  // namespace sg::h5
