#include "apps/diagnose_model.hpp"

#include "core/config.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace fs = std::filesystem;

namespace sg::app {

double FreeParam::value(double u) const {
  u = std::clamp(u, 0.0, 1.0);
  return log ? lo * std::pow(hi / lo, u) : lo + u * (hi - lo);
}

double FreeParam::unit(double v) const {
  const double u = log ? std::log(v / lo) / std::log(hi / lo) : (v - lo) / (hi - lo);
  return std::clamp(u, 0.0, 1.0);
}

namespace {
Mechanism mechanism(std::string name, std::string cause, Signature sig, FreeParam param, ParamSet fixed, bool rubber) {
  Mechanism m;
  m.name = std::move(name), m.cause = std::move(cause), m.signature = sig;
  m.param = std::move(param), m.fixed = std::move(fixed), m.needs_rubber = rubber;
  return m;
}

FreeParam param(std::string key, double lo, double hi, bool log) {
  FreeParam p;
  p.key = std::move(key), p.lo = lo, p.hi = hi, p.log = log;
  return p;
}
}  // namespace

std::vector<Mechanism> candidate_mechanisms() {
  ParamSet hertz, visco, soft;
  hertz.strings.push_back({"contact.law", "hertz"});
  hertz.numbers.push_back({"contact.hertz_depth", kHertzDepth});
  visco.numbers.push_back({"grains.soft.maxwell_ratio", 0.5});
  soft.rubber = "soft";
  return {
      mechanism("wall_friction",
                "side-wall friction of the oedometer: part of the piston stress is carried by the walls, more so in taller samples",
                Signature::wall_height, param("contact.wall.mu", 0.0, 0.6, false), {}, false),
      mechanism("rolling_resistance", "rolling resistance of disc contacts (the shape proxy of angular grains): looser packings",
                Signature::offset, param("contact.rolling_mu", 0.0, 0.5, false), {}, false),
      // Only k_n / sqrt(d_ref) is identifiable (f_n = k_n L d sqrt(d / d_ref)):
      // d_ref is held at 1 mm and k_n, the secant stiffness there, is the
      // parameter, in place of the baseline's linear k_n if that is free.
      mechanism("hertz_contact", "nonlinear (Hertz-type, stiffening) normal contact between rigid grains", Signature::curvature,
                param("contact.kn", 1e6, 1e9, true), hertz, false),
      mechanism("rubber_viscosity", "rate-dependent (viscoelastic) rubber: a Maxwell branch on the Neo-Hookean rubber grains",
                Signature::rate, param("grains.soft.maxwell_time", 1e-3, 1.0, true), visco, true),
      mechanism("deformable_rubber",
                "rubber grains deform (EFG Neo-Hookean bodies) instead of acting as rigid discs with a soft contact",
                Signature::rubber_stress, param("grains.soft.E", 1e6, 5e7, true), soft, true),
  };
}

namespace {

std::vector<FreeParam> read_free(ConfigTable& root) {
  ConfigTable t = root.table("free");
  std::vector<FreeParam> free;
  for (const std::string& k : t.keys()) {
    const toml::array* a = t.array(k);
    if (!a || a->size() != 2 || !a->get(0)->is_number() || !a->get(1)->is_number())
      t.fail(k, "expected [low, high] bounds");
    FreeParam p = param(k, a->get(0)->value<double>().value(), a->get(1)->value<double>().value(), false);
    if (!(p.hi > p.lo)) t.fail(k, "high bound must be above the low bound");
    p.log = p.lo > 0 && p.hi / p.lo >= 10;
    free.push_back(p);
  }
  t.finish();
  if (free.empty()) root.fail("free", "the baseline needs at least one free parameter [low, high]");
  return free;
}

}  // namespace

DiagnoseModel read_diagnose_model(const std::string& path) {
  ConfigFile file(path);
  ConfigTable root = file.root();
  DiagnoseModel m;
  m.source = path;
  {
    ConfigTable t = root.table("model");
    const std::string cfg = t.string("config", "");
    if (cfg.empty()) t.fail("config", "the baseline needs its deposition config");
    const fs::path p = fs::path(cfg).is_absolute() ? fs::path(cfg) : fs::path(path).parent_path() / cfg;
    if (!fs::exists(p)) t.fail("config", "not found: " + p.string());
    m.spec.base_path = p.string();
    m.spec.base = ConfigFile(p.string()).doc();
    m.spec.rubber = t.string("rubber", "disk");
    if (m.spec.rubber != "disk" && m.spec.rubber != "soft") t.fail("rubber", "must be \"disk\" or \"soft\"");
    t.finish();
  }
  m.free = read_free(root);
  {
    ConfigTable t = root.table("calibration");
    m.calibration = t.strings("series", {});
    if (m.calibration.empty()) t.fail("series", "name the calibration series (the others are held out)");
    t.finish();
  }
  {
    ConfigTable t = root.table("diagnose");
    std::vector<std::string> all;
    for (const Mechanism& k : candidate_mechanisms()) all.push_back(k.name);
    m.candidates = t.strings("candidates", all);
    for (const std::string& c : m.candidates)
      if (std::find(all.begin(), all.end(), c) == all.end()) t.fail("candidates", "unknown mechanism \"" + c + "\"");
    m.samples = static_cast<int>(t.integer("samples", m.samples, 1));
    m.max_evaluations = static_cast<int>(t.integer("max_evaluations", m.max_evaluations, 4));
    m.test_top = static_cast<int>(t.integer("test_top", m.test_top, 1));
    m.jobs = static_cast<int>(t.integer("jobs", m.jobs, 0));
    m.min_gain = t.number("min_gain", m.min_gain, Range::fraction);
    m.min_delta_bic = t.number("min_delta_bic", m.min_delta_bic, Range::non_negative);
    m.replicate = t.boolean("replicate", m.replicate);
    const std::string cmp = t.string("compare", "change");
    if (cmp != "change" && cmp != "void_ratio") t.fail("compare", "must be \"change\" (e - e at the first stress) or \"void_ratio\"");
    m.anchored = cmp == "change";
    t.finish();
  }
  root.finish();
  return m;
}

}  // namespace sg::app
