#pragma once
// Child processes of the benchmark rows that time whole commands (pores,
// full-scale runs), and the values they print.
#include <string>
#include <vector>

namespace sg::bench {

struct Proc {
  int code = -1;
  double seconds = 0, peak_mb = 0;  // [s] wall time, [MB] peak resident memory
  std::string out;                  // stdout and stderr
};

// Runs argv (argv[0] a path) with stdout and stderr into the file log.
Proc run(const std::vector<std::string>& argv, const std::string& log);

// The number after "key": in a JSON text, the first one after the key
// `within` when given (our summaries repeat names across objects); NaN if absent.
double json_value(const std::string& text, const std::string& key, const std::string& within = "");

std::string slurp(const std::string& path);

// printf-style text of up to five numbers, for the rows' notes.
std::string fmt(const char* f, double a, double b = 0, double c = 0, double d = 0, double e = 0);

}  // namespace sg::bench
