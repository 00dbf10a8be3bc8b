#include "core/run_output.hpp"

#include "geometry/input_error.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace sg {
namespace fs = std::filesystem;

namespace {
// All of `content` to fd (write(2) may take less than asked); false with
// errno set on failure (ENOSPC: disk full, EFBIG: over a size limit).
bool write_all(int fd, const std::string& content) {
  for (std::size_t done = 0; done < content.size();) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = EIO;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

[[noreturn]] void write_failed(const std::string& what, const std::string& tmp, int err) {
  std::remove(tmp.c_str());  // no half-written file, under any name
  throw std::runtime_error(what + ": " + std::strerror(err));
}
}  // namespace

void write_file_atomic(const std::string& path, const std::string& content, bool durable) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);  // less the umask, as fopen
  if (fd < 0) throw std::runtime_error("cannot write " + tmp + ": " + std::strerror(errno));
  const bool written = write_all(fd, content) && (!durable || ::fsync(fd) == 0);
  const int err = errno;
  const bool closed = ::close(fd) == 0;  // NFS reports some failures only here
  if (!written || !closed) write_failed("cannot write " + path, tmp, written ? errno : err);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) write_failed("cannot rename " + tmp + " to " + path, tmp, errno);
}

RunDirectory::RunDirectory(const std::string& dir, bool force) : dir_(dir) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw InputError(dir, 0, "", "output path exists and is not a directory");
    if (!fs::is_empty(dir, ec) && !force)
      throw InputError(dir, 0, "", "output directory exists and is not empty (use --force to overwrite)");
  }
  fs::create_directories(dir + "/snapshots", ec);
  if (ec) throw InputError(dir, 0, "", "cannot create output directory: " + ec.message());
  // The probe holds a few bytes: a full disk still takes an empty file.
  const std::string probe = dir + "/.write_probe";
  try {
    write_file_atomic(probe, "softgrain\n");
  } catch (const std::runtime_error& e) {
    throw InputError(dir, 0, "", std::string("output directory is not writable: ") + e.what());
  }
  fs::remove(probe, ec);
}

std::string read_file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void RunDirectory::write(const std::string& name, const std::string& content) const {
  write_file_atomic(file(name), content);
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string json_quote(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\', o += c;
    else if (c == '\n') o += "\\n";
    else if (static_cast<unsigned char>(c) < 0x20) o += ' ';
    else o += c;
  }
  return o + "\"";
}

Json& Json::num(const std::string& k, double v) { items_.emplace_back(k, json_number(v)); return *this; }
Json& Json::integer(const std::string& k, std::int64_t v) { items_.emplace_back(k, std::to_string(v)); return *this; }
Json& Json::boolean(const std::string& k, bool v) { items_.emplace_back(k, v ? "true" : "false"); return *this; }
Json& Json::str(const std::string& k, const std::string& v) { items_.emplace_back(k, json_quote(v)); return *this; }
Json& Json::obj(const std::string& k, const Json& v) {
  std::string tag(1, '\x01');  // appended, not "\x01" + ...: GCC 12 false -Wrestrict
  tag += std::to_string(objects_.size());
  items_.emplace_back(k, tag);
  objects_.emplace_back(k, v);
  return *this;
}
Json& Json::array(const std::string& k, const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + json_number(v[i]);
  items_.emplace_back(k, s + "]");
  return *this;
}

Json& Json::strings(const std::string& k, const std::vector<std::string>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + json_quote(v[i]);
  items_.emplace_back(k, s + "]");
  return *this;
}

std::string Json::dump(int indent) const {
  const std::string pad(indent + 2, ' ');
  std::string s = "{\n";
  for (std::size_t i = 0; i < items_.size(); ++i) {
    const auto& [k, v] = items_[i];
    s += pad + json_quote(k) + ": ";
    if (!v.empty() && v[0] == '\x01') s += objects_[std::stoul(v.substr(1))].second.dump(indent + 2);
    else s += v;
    s += i + 1 < items_.size() ? ",\n" : "\n";
  }
  return s + std::string(indent, ' ') + "}";
}

void check_output_dir(const std::string& out, bool force) {
  std::error_code ec;
  if (!fs::exists(out, ec)) return;
  if (!fs::is_directory(out, ec)) throw InputError(out, 0, "", "output path exists and is not a directory");
  if (!fs::is_empty(out, ec) && !force)
    throw InputError(out, 0, "", "output directory exists and is not empty (use --force to overwrite)");
}

void commit_output_dir(const std::string& out, const std::vector<std::pair<std::string, std::string>>& files) {
  const std::string tmp = out + ".tmp-" + std::to_string(getpid());
  std::error_code ec;
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp, ec);
  if (ec) throw InputError(out, 0, "", "cannot create the output directory: " + ec.message());
  try {
    for (const auto& [name, content] : files) write_file_atomic(tmp + "/" + name, content);
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  fs::remove_all(out, ec);
  fs::rename(tmp, out, ec);
  if (ec) {
    fs::remove_all(tmp, ec);
    throw std::runtime_error("cannot rename " + tmp + " to " + out + ": " + ec.message());
  }
}

}  // namespace sg
