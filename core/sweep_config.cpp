#include "core/sweep_config.hpp"

#include "core/config.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <sstream>

namespace sg {
namespace fs = std::filesystem;

namespace {
std::string resolve(const std::string& sweep_file, const std::string& p) {
  if (p.empty() || fs::path(p).is_absolute()) return p;
  return (fs::path(sweep_file).parent_path() / p).string();
}

SweepAxis read_axis(ConfigTable& grid, const std::string& key) {
  SweepAxis a;
  a.key = key;
  a.line = grid.line_of(key);
  const toml::array* arr = grid.array(key);
  if (!arr || arr->empty()) grid.fail(key, "expected a non-empty array of values");
  std::set<std::string> seen;
  for (const toml::node& v : *arr) {
    std::ostringstream label;
    double number = std::numeric_limits<double>::quiet_NaN();
    if (auto d = v.value_exact<double>()) label << *d, number = *d;
    else if (auto i = v.value_exact<std::int64_t>()) label << *i, number = static_cast<double>(*i);
    else if (auto s = v.value_exact<std::string>()) label << *s;
    else if (auto b = v.value_exact<bool>()) label << (*b ? "true" : "false");
    else grid.fail(key, "values must be numbers, strings or booleans");
    if (!seen.insert(label.str()).second) grid.fail(key, std::string("value ").append(label.str()).append(" is listed twice"));
    a.labels.push_back(label.str());
    a.numbers.push_back(number);
    a.values.push_back(v);
  }
  return a;
}

void read_oedometer_part(ConfigTable& root, SweepConfig& s) {
  if (!root.has("oedometer")) return;
  s.oedometer = true;
  ConfigTable t = root.table("oedometer");
  const std::string cfg = resolve(s.source, t.string("config", ""));
  if (!cfg.empty()) {
    if (!fs::exists(cfg)) t.fail("config", "oedometer config not found: " + cfg);
    s.oedo = read_oedometer_config(cfg);
  }
  s.oedo_sets_limits = s.oedo.e_max > s.oedo.e_min;
  ConfigTable at = t.table("at");
  for (const std::string& k : at.keys()) {
    int axis = -1;
    for (std::size_t i = 0; i < s.grid.size(); ++i)
      if (s.grid[i].key == k) axis = static_cast<int>(i);
    if (axis < 0) at.fail(k, "not an axis of [grid]");
    const double v = at.number(k, 0);
    bool listed = false;
    for (double x : s.grid[axis].numbers) listed = listed || x == v;
    if (!listed) at.fail(k, "value is not one of the axis values");
    s.oedo_at.emplace_back(axis, v);
  }
  at.finish();
  t.finish();
  if (!s.oedo_sets_limits && s.limits_over.empty())
    root.fail("oedometer", "needs [limits] over = AXIS (e_min/e_max from the sweep) or stop.e_min/e_max "
                           "in its config, for the relative-density stop");
}
}  // namespace

SweepConfig read_sweep_config(const std::string& path) {
  ConfigFile file(path);
  ConfigTable root = file.root();
  SweepConfig s;
  s.source = path;
  {
    ConfigTable t = root.table("sweep");
    s.base = resolve(path, t.string("base", ""));
    if (!s.base.empty() && !fs::exists(s.base)) t.fail("base", "deposition config not found: " + s.base);
    if (const toml::array* a = t.array("seeds")) {
      s.seeds.clear();
      for (const toml::node& v : *a) {
        auto i = v.value_exact<std::int64_t>();
        if (!i || *i < 0) t.fail("seeds", "expected an array of non-negative integers");
        s.seeds.push_back(*i);
      }
      if (s.seeds.empty()) t.fail("seeds", "expected at least one seed");
    }
    s.grains = static_cast<int>(t.integer("grains", 0, 0));
    s.jobs = static_cast<int>(t.integer("jobs", 0, 0));
    s.threads = static_cast<int>(t.integer("threads", 1, 1));
    t.finish();
  }
  {
    ConfigTable g = root.table("grid");
    for (const std::string& k : g.keys()) {
      if (k == "run.seed") g.fail(k, "seeds are listed in sweep.seeds");
      s.grid.push_back(read_axis(g, k));
    }
    g.finish();
    // In the file's order (toml++ keeps keys sorted): the first axis varies slowest.
    std::stable_sort(s.grid.begin(), s.grid.end(), [](const SweepAxis& a, const SweepAxis& b) { return a.line < b.line; });
  }
  {
    ConfigTable t = root.table("limits");
    s.limits_over = t.string("over", "");
    bool found = s.limits_over.empty();
    for (const SweepAxis& a : s.grid) found = found || a.key == s.limits_over;
    if (!found) t.fail("over", "not an axis of [grid]: " + s.limits_over);
    s.limits_measure = t.string("measure", s.limits_measure);
    if (s.limits_measure != "hull" && s.limits_measure != "window") t.fail("measure", "must be \"hull\" or \"window\"");
    t.finish();
  }
  read_oedometer_part(root, s);
  root.finish();
  expand_sweep(s);  // every generated config is checked before anything runs
  return s;
}

namespace {
std::string sanitize(const std::string& s) {
  std::string o;
  for (char ch : s) o += (std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '-' || ch == '+') ? ch : '_';
  return o;
}

// Short axis names for run directories: the last part of the key, or the
// whole key when two axes share it.
std::vector<std::string> short_names(const std::vector<SweepAxis>& grid) {
  std::vector<std::string> n;
  for (const SweepAxis& a : grid) n.push_back(a.key.substr(a.key.rfind('.') + 1));
  for (std::size_t i = 0; i < n.size(); ++i)
    for (std::size_t j = 0; j < n.size(); ++j)
      if (i != j && n[i] == grid[j].key.substr(grid[j].key.rfind('.') + 1)) n[i] = sanitize(grid[i].key);
  return n;
}

// An error about an overridden key belongs to the sweep file's axis line.
[[noreturn]] void rethrow_at_axis(const SweepConfig& s, const InputError& e) {
  for (const SweepAxis& a : s.grid)
    if (e.key() == a.key) throw InputError(s.source, a.line, "grid." + a.key, e.what());
  throw e;
}

DepositionConfig configure(const SweepConfig& s, const toml::table& base, const std::vector<int>& index,
                           std::int64_t seed) {
  toml::table doc = base;
  for (std::size_t k = 0; k < s.grid.size(); ++k) {
    const SweepAxis& a = s.grid[k];
    if (!set_dotted(doc, a.key, *a.values.get(index[k])))
      throw InputError(s.source, a.line, "grid." + a.key, "a part of the key is not a table in the base config");
  }
  if (!set_dotted(doc, "run.seed", toml::value<std::int64_t>(seed)))
    throw InputError(s.base, 0, "run", "expected a table");
  ConfigFile file(s.base.empty() ? s.source : s.base, std::move(doc));
  DepositionConfig c;
  try {
    c = read_deposition_config(file);
  } catch (const InputError& e) {
    rethrow_at_axis(s, e);
  }
  if (s.grains > 0) {  // same aspect ratio and grid rows per column: the box scales with sqrt(N)
    const double f = std::sqrt(static_cast<double>(s.grains) / c.count);
    c.count = s.grains;
    c.box_width *= f;
    c.box_height *= f;
  }
  return c;
}
}  // namespace

std::vector<SweepRun> expand_sweep(const SweepConfig& s) {
  toml::table base;
  if (!s.base.empty()) {
    const ConfigFile f(s.base);  // parse errors name the base file
    base = f.doc();
  }
  const std::vector<std::string> shorts = short_names(s.grid);
  std::vector<int> index(s.grid.size(), 0);
  std::vector<SweepRun> runs;
  for (int point = 0;; ++point) {
    std::string stem;
    for (std::size_t k = 0; k < s.grid.size(); ++k)
      stem += shorts[k] + sanitize(s.grid[k].labels[index[k]]) + "_";
    for (std::size_t i = 0; i < s.seeds.size(); ++i) {
      SweepRun r;
      r.point = point, r.index = index, r.seed = s.seeds[i];
      r.name = stem + "seed" + std::to_string(r.seed);
      r.config = configure(s, base, index, r.seed);
      if (i == 0) {  // box and grid checks, once per grid point
        try {
          build_deposition(r.config);
        } catch (const InputError& e) {
          rethrow_at_axis(s, e);
        }
      }
      runs.push_back(std::move(r));
    }
    std::size_t k = s.grid.size();  // next point, last axis fastest
    while (k > 0 && ++index[k - 1] == static_cast<int>(s.grid[k - 1].labels.size())) index[--k] = 0;
    if (k == 0) break;
  }
  return runs;
}

std::string to_toml(const SweepConfig& s) {
  std::ostringstream o;
  o.precision(17);
  o << "# softgrain sweep: effective configuration\n# source: " << s.source << "\n\n[sweep]\nbase = \""
    << (s.base.empty() ? "" : fs::absolute(s.base).lexically_normal().string()) << "\"\nseeds = [";
  for (std::size_t i = 0; i < s.seeds.size(); ++i) o << (i ? ", " : "") << s.seeds[i];
  o << "]\ngrains = " << s.grains << "\njobs = " << s.jobs << "\nthreads = " << s.threads << "\n\n[grid]\n";
  for (const SweepAxis& a : s.grid) o << '"' << a.key << "\" = " << a.values << "\n";
  o << "\n[limits]\nover = \"" << s.limits_over << "\"\nmeasure = \"" << s.limits_measure << "\"\n";
  if (s.oedometer) {
    o << "\n# [oedometer]: its effective config is each oedometer run's config.toml\n[oedometer]\nat = {";
    for (std::size_t i = 0; i < s.oedo_at.size(); ++i)
      o << (i ? ", " : " ") << '"' << s.grid[s.oedo_at[i].first].key << "\" = " << s.oedo_at[i].second;
    o << " }\n";
  }
  return o.str();
}

}  // namespace sg
