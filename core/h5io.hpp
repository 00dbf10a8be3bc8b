#pragma once
// Small HDF5 helpers for files read back by softgrain (checkpoints): RAII
// ids, typed datasets and attributes, and readers that treat the file as
// hostile. Every reader checks rank, shape and that the stored bytes exist
// before it allocates (a corrupt header must not ask for terabytes), and
// turns every failure into InputError naming the file and the dataset.
#include "geometry/contour.hpp"
#include "geometry/input_error.hpp"

#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace sg::h5 {

using geom::Vec2;

// Closes with the matching H5?close.
struct Id {
  hid_t id;
  herr_t (*close)(hid_t);
  Id(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  ~Id() { if (id >= 0) close(id); }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  operator hid_t() const { return id; }
};

template <class T> hid_t type();
template <> inline hid_t type<double>() { return H5T_NATIVE_DOUBLE; }
template <> inline hid_t type<std::int32_t>() { return H5T_NATIVE_INT32; }
template <> inline hid_t type<std::int64_t>() { return H5T_NATIVE_INT64; }
template <> inline hid_t type<std::uint8_t>() { return H5T_NATIVE_UINT8; }
template <> inline hid_t type<std::uint64_t>() { return H5T_NATIVE_UINT64; }

// Writing (errors are std::runtime_error: an output problem, not bad input).
//
// A file to write is built in memory (HDF5's core driver, no backing store)
// and its bytes go to disk with checked system calls (write_file_atomic):
// HDF5 itself never meets a full disk. It must not: HDF5 1.10 caches
// metadata until the close, and after a close that failed it crashes in its
// exit handler (found by tests/regression/test_write_failure_cli.cpp).
class MemoryFile {
 public:
  explicit MemoryFile(hid_t fcpl = H5P_DEFAULT);
  ~MemoryFile();
  MemoryFile(const MemoryFile&) = delete;
  MemoryFile& operator=(const MemoryFile&) = delete;
  operator hid_t() const { return id_; }
  std::string image();  // flushes and closes; the bytes of the file as on disk (a zeroed user block first)

 private:
  hid_t id_;
};
hid_t create_group(hid_t loc, const char* name);  // untimed: same state, same bytes
template <class T> void put(hid_t loc, const char* name, const std::vector<T>& v, hsize_t cols = 1);
void put_xy(hid_t loc, const char* name, const std::vector<Vec2>& v);
void put_text(hid_t loc, const char* name, const std::string& s);  // uint8 bytes
template <class T> void attr(hid_t loc, const char* name, T value);
void attr_str(hid_t loc, const char* name, const std::string& s);

[[noreturn]] void fail(const std::string& file, const std::string& key, const std::string& what);  // InputError

// Reading: `file` is the path for messages. rows < 0: any number of rows.
template <class T>
std::vector<T> get(hid_t loc, const std::string& path, const std::string& file, long rows, int cols = 1);
std::vector<Vec2> get_xy(hid_t loc, const std::string& path, const std::string& file, long rows);
std::string get_text(hid_t loc, const std::string& path, const std::string& file);
template <class T> T get_attr(hid_t loc, const char* name, const std::string& file);
std::string get_attr_str(hid_t loc, const char* name, const std::string& file);

}  // namespace sg::h5
