#pragma once
// The one error type for bad user input (configs, shape files, snapshots,
// images, measured data). The command line prints what() as
//   error: FILE:LINE: key: what is wrong
// and exits non-zero; nothing else is printed (no stack trace).
#include <stdexcept>
#include <string>

namespace sg {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, long line, std::string key, const std::string& what)
      : std::runtime_error(format(file, line, key, what)),
        file_(std::move(file)), key_(std::move(key)), line_(line) {}
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }
  long line() const { return line_; }

 private:
  static std::string format(const std::string& f, long line, const std::string& k,
                            const std::string& w) {
    // append, not "literal" + string: GCC 12 -O2 warns (-Wrestrict, a false
    // positive) on the inlined operator+ in every file that throws.
    std::string s = f;
    if (line > 0) s.append(":").append(std::to_string(line));
    if (!k.empty()) s.append(": ").append(k);
    return s.append(": ").append(w);
  }
  std::string file_, key_;
  long line_;
};

}  // namespace sg
