#pragma once
// A run writes one directory (DESIGN.md section 6). Every file is written to
// a temporary name and renamed into place, so a killed run never leaves a
// half-written file under its final name.
#include <cstdint>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace sg {

class RunDirectory {
 public:
  // Creates dir (and dir/snapshots). An existing non-empty directory is an
  // error unless force; an unwritable one is an error before the run starts.
  RunDirectory(const std::string& dir, bool force);
  const std::string& path() const { return dir_; }
  std::string file(const std::string& name) const { return dir_ + "/" + name; }
  void write(const std::string& name, const std::string& content) const;  // atomic

 private:
  std::string dir_;
};

// The whole file as bytes ("" if it cannot be read): configs and
// checkpoints read back by the run commands.
std::string read_file_bytes(const std::string& path);

// Writes path.tmp and renames it onto path; a failed write (a full disk)
// removes path.tmp, leaves an older file at path as it was, and throws
// std::runtime_error naming path and the system's reason. durable: fsync
// before the rename (a crash after it finds the whole file).
void write_file_atomic(const std::string& path, const std::string& content, bool durable = false);

// A command's OUT that is written in one piece: check_output_dir before any
// work (absent, empty, or any directory with force; InputError otherwise),
// then commit_output_dir writes every (name, content) into OUT.tmp-PID and
// renames it onto OUT, so bad input or a failure leaves no half-written OUT.
void check_output_dir(const std::string& out, bool force);
void commit_output_dir(const std::string& out, const std::vector<std::pair<std::string, std::string>>& files);

// Minimal JSON object writer: enough for summary files, keys in given order.
class Json {
 public:
  Json& num(const std::string& key, double v);
  Json& integer(const std::string& key, std::int64_t v);
  Json& boolean(const std::string& key, bool v);
  Json& str(const std::string& key, const std::string& v);
  Json& obj(const std::string& key, const Json& v);
  Json& array(const std::string& key, const std::vector<double>& v);
  Json& strings(const std::string& key, const std::vector<std::string>& v);
  std::string dump(int indent = 0) const;

 private:
  std::vector<std::pair<std::string, std::string>> items_;  // key, raw JSON value
  std::vector<std::pair<std::string, Json>> objects_;
};

std::string json_number(double v);  // finite -> shortest round-trip text, else null
std::string json_quote(const std::string& s);

}  // namespace sg
