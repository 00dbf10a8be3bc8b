#include "core/checkpoint.hpp"

#include "core/h5io.hpp"
#include "core/signals.hpp"
#include "core/run_output.hpp"
#include "core/state_hash.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <filesystem>
#include <stdexcept>

namespace sg {
namespace fs = std::filesystem;
using h5::Id;

double ProtocolState::value(const std::string& name) const {
  for (const auto& [k, v] : values)
    if (k == name) return v;
  throw std::out_of_range("checkpoint: no protocol value " + name);
}

void ProtocolState::set(const std::string& name, double v) {
  for (auto& [k, x] : values)
    if (k == name) {
      x = v;
      return;
    }
  values.emplace_back(name, v);
}

std::string config_fixed_part(const std::string& config) {
  std::istringstream in(config);
  std::string out, line;
  while (std::getline(in, line))
    if (line.rfind("max_time = ", 0) != 0) out += line + '\n';
  return out;
}

namespace {
void need(bool ok, const std::string& file, const std::string& key, const std::string& what);

// --- writing -----------------------------------------------------------------
void write_bodies(const World& w, hid_t file) {
  Id g(h5::create_group(file, "bodies"), H5Gclose);
  const Bodies& b = w.bodies();
  std::vector<std::uint8_t> kind;
  for (BodyKind k : b.kind) kind.push_back(static_cast<std::uint8_t>(k));
  h5::put(g, "kind", kind);
  h5::put(g, "shape", b.shape);
  h5::put_xy(g, "position", b.x);
  h5::put_xy(g, "velocity", b.v);
  h5::put(g, "angle", b.theta);
  h5::put(g, "omega", b.omega);
  h5::put(g, "inertia", b.inertia);
}

// The stress control of every wall (core/servo.hpp): settings and the
// integral state, one row per wall; a protocol may switch a servo on and off.
void write_servos(const World& w, hid_t walls) {
  Id g(h5::create_group(walls, "servo"), H5Gclose);
  std::vector<std::uint8_t> active, capped;
  std::vector<double> stress, length, relaxation, max_speed, ratio, v_integral;
  for (const Wall& wl : w.walls()) {
    const WallServo& s = wl.servo;
    active.push_back(s.active), capped.push_back(s.capped), stress.push_back(s.stress), length.push_back(s.length);
    relaxation.push_back(s.relaxation), max_speed.push_back(s.max_speed), ratio.push_back(s.integral_ratio);
    v_integral.push_back(s.v_integral);
  }
  h5::put(g, "active", active);
  h5::put(g, "capped", capped);
  h5::put(g, "stress", stress);
  h5::put(g, "length", length);
  h5::put(g, "relaxation", relaxation);
  h5::put(g, "max_speed", max_speed);
  h5::put(g, "integral_ratio", ratio);
  h5::put(g, "v_integral", v_integral);
}

void write_soft_walls(const World& w, hid_t file) {
  {
    Id g(h5::create_group(file, "soft"), H5Gclose);
    h5::put_xy(g, "p", w.soft().p);
    h5::put_xy(g, "v", w.soft().v);
    // Maxwell branches (meshfree/maxwell.hpp): 6 doubles per quadrature
    // point of each viscoelastic soft body; absent when none is.
    if (!w.soft().maxwell.empty()) h5::put(g, "maxwell", w.soft().maxwell);
  }
  Id g(h5::create_group(file, "walls"), H5Gclose);
  std::vector<Vec2> a, b, v, f;
  for (const Wall& wl : w.walls()) a.push_back(wl.a), b.push_back(wl.b), v.push_back(wl.velocity), f.push_back(wl.force);
  h5::put_xy(g, "a", a);
  h5::put_xy(g, "b", b);
  h5::put_xy(g, "velocity", v);
  h5::put_xy(g, "force", f);
  write_servos(w, g);
}

void write_energy(const EnergyBalance& e, hid_t file) {
  Id g(h5::create_group(file, "energy"), H5Gclose);
  h5::attr(g, "kinetic", e.kinetic);
  h5::attr(g, "gravity", e.gravity);
  h5::attr(g, "stored", e.stored);
  h5::attr(g, "elastic", e.elastic);
  h5::attr(g, "damping", e.damping);
  h5::attr(g, "friction", e.friction);
  h5::attr(g, "wall_work", e.wall_work);
  h5::attr(g, "initial", e.initial);
}

void write_broad_phase(const WorldHistory& h, hid_t file) {
  Id g(h5::create_group(file, "broad_phase"), H5Gclose);
  std::vector<std::int32_t> a, b, node;
  std::vector<std::uint8_t> pass;
  std::vector<std::int64_t> offset{0};
  std::vector<Vec2> xi;
  std::vector<double> et;
  for (const PairState& p : h.pairs) {
    a.push_back(p.id.a), b.push_back(p.id.b);
    for (const TangentSpring& s : p.springs) node.push_back(s.node), pass.push_back(s.pass), xi.push_back(s.xi), et.push_back(s.et);
    offset.push_back(static_cast<std::int64_t>(node.size()));
  }
  h5::put(g, "pair_a", a);
  h5::put(g, "pair_b", b);
  h5::put(g, "spring_offset", offset);
  h5::put(g, "spring_node", node);
  h5::put(g, "spring_pass", pass);
  h5::put_xy(g, "spring_xi", xi);
  h5::put(g, "spring_et", et);
  std::vector<Vec2> lo, hi;
  for (const Aabb& bx : h.ref_box) lo.push_back(bx.lo), hi.push_back(bx.hi);
  h5::put_xy(g, "ref_x", h.ref_x);
  h5::put(g, "ref_theta", h.ref_theta);
  h5::put_xy(g, "ref_box_lo", lo);
  h5::put_xy(g, "ref_box_hi", hi);
  h5::put_xy(g, "ref_wall", h.ref_wall);
}

void write_protocol(const ProtocolState& p, hid_t file) {
  Id g(h5::create_group(file, "protocol"), H5Gclose);
  // Names and values as datasets, not attributes: iterating the attributes
  // of a damaged file crashes inside HDF5 1.10 (found by fuzz_checkpoint).
  std::string names;
  std::vector<double> values;
  for (const auto& [k, v] : p.values) names += k + '\n', values.push_back(v);
  h5::put_text(g, "names", names);
  h5::put(g, "values", values);
  h5::put_text(g, "config", p.config);
  h5::put_text(g, "timeseries", p.timeseries);
  if (p.table.empty()) return;
  h5::put(g, "table", p.table);
  h5::put(g, "table_width", std::vector<std::int32_t>{p.table_width});
}

// The first 512 bytes of a checkpoint are an HDF5 user block (HDF5 and
// h5py skip it) holding a checksum of the rest of the file. A damaged or
// cut file is rejected before HDF5 parses it: HDF5 1.10 crashes on some
// damaged object headers (found by fuzz_snapshot) instead of failing.
constexpr std::size_t seal_size = 512;
constexpr const char* seal_tag = "softgrain-checkpoint fnv1a64 ";

std::uint64_t fnv1a(const std::string& bytes, std::size_t from) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t i = from; i < bytes.size(); ++i) h = (h ^ static_cast<unsigned char>(bytes[i])) * 1099511628211ull;
  return h;
}


// The tag goes into the user block of the image in memory, before any byte
// reaches the disk.
void seal(std::string& bytes) {
  char tag[64];
  std::snprintf(tag, sizeof tag, "%s%016llx\n", seal_tag, static_cast<unsigned long long>(fnv1a(bytes, seal_size)));
  bytes.replace(0, std::strlen(tag), tag);
}

void check_seal(const std::string& path) {
  const std::string bytes = read_file_bytes(path);
  const std::string tag(seal_tag);
  need(bytes.size() > seal_size && bytes.compare(0, tag.size(), tag) == 0, path, "",
       "not a sealed softgrain checkpoint (truncated or damaged)");
  char want[32];
  std::snprintf(want, sizeof want, "%016llx", static_cast<unsigned long long>(fnv1a(bytes, seal_size)));
  need(bytes.compare(tag.size(), 16, want) == 0, path, "", "checksum mismatch (truncated or damaged file)");
}

// The file's bytes, built in memory: HDF5 never meets a full disk (core/h5io.hpp).
std::string write_file(const World& w, const ProtocolState& p) {
  Id fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
  H5Pset_userblock(fcpl, seal_size);
  h5::MemoryFile file(fcpl);
  h5::attr_str(file, "schema", "softgrain-checkpoint");
  h5::attr<std::int32_t>(file, "schema_version", checkpoint_schema_version);
  h5::attr_str(file, "softgrain_version", SOFTGRAIN_VERSION);
  h5::attr_str(file, "protocol", p.protocol);
  h5::attr<std::int64_t>(file, "step", w.step_count());
  h5::attr<double>(file, "time", w.time());
  h5::attr<double>(file, "dt", w.dt());
  h5::attr<std::uint64_t>(file, "state_hash", state_hash(w));
  const WorldHistory h = w.history();
  write_bodies(w, file);
  write_soft_walls(w, file);
  write_energy(h.energy, file);
  write_broad_phase(h, file);
  write_protocol(p, file);
  return file.image();
}

// --- reading -----------------------------------------------------------------
void need(bool ok, const std::string& file, const std::string& key, const std::string& what) {
  if (!ok) h5::fail(file, key, what);
}

void need_finite(const std::vector<Vec2>& v, const std::string& file, const std::string& key) {
  for (const Vec2& x : v) need(std::isfinite(x.x()) && std::isfinite(x.y()), file, key, "non-finite value");
}
void need_finite(const std::vector<double>& v, const std::string& file, const std::string& key) {
  for (double x : v) need(std::isfinite(x), file, key, "non-finite value");
}

// The checkpoint must describe the bodies the config built, in order.
void read_bodies(hid_t file, const std::string& f, World& w) {
  Bodies& b = w.bodies();
  const long n = static_cast<long>(b.size());
  const std::vector<std::uint8_t> kind = h5::get<std::uint8_t>(file, "bodies/kind", f, n);
  const std::vector<std::int32_t> shape = h5::get<std::int32_t>(file, "bodies/shape", f, n);
  for (long i = 0; i < n; ++i)
    need(kind[i] == static_cast<std::uint8_t>(b.kind[i]) && shape[i] == b.shape[i], f, "bodies",
         "body " + std::to_string(i) + " differs from the one the configuration builds");
  b.x = h5::get_xy(file, "bodies/position", f, n);
  b.v = h5::get_xy(file, "bodies/velocity", f, n);
  b.theta = h5::get<double>(file, "bodies/angle", f, n);
  b.omega = h5::get<double>(file, "bodies/omega", f, n);
  b.inertia = h5::get<double>(file, "bodies/inertia", f, n);
  need_finite(b.x, f, "bodies/position");
  need_finite(b.v, f, "bodies/velocity");
  need_finite(b.theta, f, "bodies/angle");
  need_finite(b.omega, f, "bodies/omega");
  need_finite(b.inertia, f, "bodies/inertia");
}

// Checkpoints written before servos existed have none: the walls keep the
// servo settings their configuration gave them.
void read_servos(hid_t file, const std::string& f, World& w) {
  if (H5Lexists(file, "walls/servo", H5P_DEFAULT) <= 0) return;
  const long nw = static_cast<long>(w.walls().size());
  const auto flag = [&](const char* k) { return h5::get<std::uint8_t>(file, std::string("walls/servo/") + k, f, nw); };
  const auto num = [&](const char* k) {
    std::vector<double> v = h5::get<double>(file, std::string("walls/servo/") + k, f, nw);
    need_finite(v, f, std::string("walls/servo/") + k);
    return v;
  };
  const std::vector<std::uint8_t> active = flag("active"), capped = flag("capped");
  const std::vector<double> stress = num("stress"), length = num("length"), relaxation = num("relaxation"),
                            max_speed = num("max_speed"), ratio = num("integral_ratio"), vi = num("v_integral");
  for (long k = 0; k < nw; ++k) {
    need(active[k] <= 1 && capped[k] <= 1 && length[k] > 0 && max_speed[k] >= 0 && ratio[k] >= 0, f, "walls/servo",
         "wall " + std::to_string(k) + ": servo settings out of range");
    w.walls()[k].servo = {active[k] == 1, stress[k], length[k], relaxation[k], max_speed[k], ratio[k], vi[k], capped[k] == 1};
  }
}

void read_soft_walls(hid_t file, const std::string& f, World& w) {
  const long m = static_cast<long>(w.soft().p.size());
  w.soft().p = h5::get_xy(file, "soft/p", f, m);
  w.soft().v = h5::get_xy(file, "soft/v", f, m);
  need_finite(w.soft().p, f, "soft/p");
  need_finite(w.soft().v, f, "soft/v");
  if (!w.soft().maxwell.empty()) {
    w.soft().maxwell = h5::get<double>(file, "soft/maxwell", f, static_cast<long>(w.soft().maxwell.size()));
    need_finite(w.soft().maxwell, f, "soft/maxwell");
  }
  const long nw = static_cast<long>(w.walls().size());
  const std::vector<Vec2> a = h5::get_xy(file, "walls/a", f, nw), b = h5::get_xy(file, "walls/b", f, nw),
                          v = h5::get_xy(file, "walls/velocity", f, nw), fo = h5::get_xy(file, "walls/force", f, nw);
  for (const auto* x : {&a, &b, &v, &fo}) need_finite(*x, f, "walls");
  for (long k = 0; k < nw; ++k) {
    Wall& wl = w.walls()[k];
    wl.a = a[k], wl.b = b[k], wl.velocity = v[k], wl.force = fo[k];
  }
  read_servos(file, f, w);
}

EnergyBalance read_energy(hid_t file, const std::string& f) {
  need(H5Lexists(file, "energy", H5P_DEFAULT) > 0, f, "energy", "missing group");
  Id g(H5Gopen2(file, "energy", H5P_DEFAULT), H5Gclose);
  need(g >= 0, f, "energy", "not a group");
  EnergyBalance e;
  e.kinetic = h5::get_attr<double>(g, "kinetic", f);
  e.gravity = h5::get_attr<double>(g, "gravity", f);
  e.stored = h5::get_attr<double>(g, "stored", f);
  e.elastic = h5::get_attr<double>(g, "elastic", f);
  e.damping = h5::get_attr<double>(g, "damping", f);
  e.friction = h5::get_attr<double>(g, "friction", f);
  e.wall_work = h5::get_attr<double>(g, "wall_work", f);
  e.initial = h5::get_attr<double>(g, "initial", f);
  return e;
}

// Pairs unique, body indices and spring nodes in range, springs sorted
// (the contact law merges them with the points in that order).
std::vector<PairState> read_pairs(hid_t file, const std::string& f, const World& w) {
  const std::vector<std::int32_t> a = h5::get<std::int32_t>(file, "broad_phase/pair_a", f, -1);
  const long np = static_cast<long>(a.size());
  const std::vector<std::int32_t> b = h5::get<std::int32_t>(file, "broad_phase/pair_b", f, np);
  const std::vector<std::int64_t> off = h5::get<std::int64_t>(file, "broad_phase/spring_offset", f, np + 1);
  const std::vector<std::int32_t> node = h5::get<std::int32_t>(file, "broad_phase/spring_node", f, -1);
  const long ns = static_cast<long>(node.size());
  const std::vector<std::uint8_t> pass = h5::get<std::uint8_t>(file, "broad_phase/spring_pass", f, ns);
  const std::vector<Vec2> xi = h5::get_xy(file, "broad_phase/spring_xi", f, ns);
  const std::vector<double> et = h5::get<double>(file, "broad_phase/spring_et", f, ns);
  need_finite(xi, f, "broad_phase/spring_xi");
  need_finite(et, f, "broad_phase/spring_et");
  const int nb = static_cast<int>(w.bodies().size()), nw = static_cast<int>(w.walls().size());
  need(off.front() == 0 && off.back() == ns, f, "broad_phase/spring_offset", "does not match spring_node");
  std::vector<PairState> pairs(np);
  for (long k = 0; k < np; ++k) {
    PairState& p = pairs[k];
    p.id = {a[k], b[k]};
    need(p.id.a >= 0 && p.id.a < nb && p.id.b < nb && p.id.b >= -nw && (p.id.b < 0 || p.id.a < p.id.b), f,
         "broad_phase/pair_a", "pair " + std::to_string(k) + " names no body or wall");
    need(off[k] <= off[k + 1] && off[k + 1] <= ns, f, "broad_phase/spring_offset", "not monotone");
    // Node -1 is an analytic disk contact; otherwise a node of the
    // penetrating body (pass 0: a, 1: b). Pass 2, node -1: the pair's
    // rolling spring (xi.x = elastic rolling angle [rad]).
    const int nodes = std::max(w.node_count(p.id.a), p.id.b >= 0 ? w.node_count(p.id.b) : 0);
    for (std::int64_t s = off[k]; s < off[k + 1]; ++s) {
      need((pass[s] <= 1 && node[s] >= -1 && node[s] < nodes) || (pass[s] == 2 && node[s] == -1), f, "broad_phase/spring_node",
           "spring " + std::to_string(s) + " names no contour node");
      need(s == off[k] || std::pair(pass[s - 1], node[s - 1]) < std::pair(pass[s], node[s]), f,
           "broad_phase/spring_node", "springs not sorted by (pass, node)");
      p.springs.push_back({node[s], pass[s], xi[s], et[s]});
    }
  }
  std::vector<CandidatePair> ids;
  for (const PairState& p : pairs) ids.push_back(p.id);
  std::sort(ids.begin(), ids.end());
  need(std::adjacent_find(ids.begin(), ids.end()) == ids.end(), f, "broad_phase/pair_a", "a pair appears twice");
  return pairs;
}

WorldHistory read_history(hid_t file, const std::string& f, const World& w) {
  WorldHistory h;
  h.step = h5::get_attr<std::int64_t>(file, "step", f);
  h.time = h5::get_attr<double>(file, "time", f);
  need(h.step >= 0 && std::isfinite(h.time) && h.time >= 0, f, "step", "negative step or time");
  h.energy = read_energy(file, f);
  h.pairs = read_pairs(file, f, w);
  const long n = static_cast<long>(w.bodies().size()), nw = static_cast<long>(w.walls().size());
  h.ref_x = h5::get_xy(file, "broad_phase/ref_x", f, -1);
  need(h.ref_x.empty() || static_cast<long>(h.ref_x.size()) == n, f, "broad_phase/ref_x", "one row per body expected");
  h.ref_theta = h5::get<double>(file, "broad_phase/ref_theta", f, static_cast<long>(h.ref_x.size()));
  const std::vector<Vec2> lo = h5::get_xy(file, "broad_phase/ref_box_lo", f, static_cast<long>(h.ref_x.size()));
  const std::vector<Vec2> hi = h5::get_xy(file, "broad_phase/ref_box_hi", f, static_cast<long>(h.ref_x.size()));
  for (std::size_t i = 0; i < lo.size(); ++i) h.ref_box.push_back({lo[i], hi[i]});
  h.ref_wall = h5::get_xy(file, "broad_phase/ref_wall", f, -1);
  need(h.ref_wall.empty() || static_cast<long>(h.ref_wall.size()) == nw, f, "broad_phase/ref_wall", "one row per wall expected");
  need_finite(h.ref_x, f, "broad_phase/ref_x");
  need_finite(h.ref_theta, f, "broad_phase/ref_theta");
  need_finite(h.ref_wall, f, "broad_phase/ref_wall");
  return h;
}

ProtocolState read_protocol(hid_t file, const std::string& f) {
  ProtocolState p;
  p.protocol = h5::get_attr_str(file, "protocol", f);
  const std::string names = h5::get_text(file, "protocol/names", f);
  std::vector<std::string> keys;
  for (std::size_t a = 0, b; a < names.size(); a = b + 1) {
    b = names.find('\n', a);
    need(b != std::string::npos, f, "protocol/names", "not newline-terminated names");
    keys.push_back(names.substr(a, b - a));
  }
  const std::vector<double> values = h5::get<double>(file, "protocol/values", f, static_cast<long>(keys.size()));
  for (std::size_t k = 0; k < keys.size(); ++k) p.values.emplace_back(keys[k], values[k]);
  p.config = h5::get_text(file, "protocol/config", f);
  p.timeseries = h5::get_text(file, "protocol/timeseries", f);
  if (H5Lexists(file, "protocol/table", H5P_DEFAULT) <= 0) return p;
  p.table = h5::get<double>(file, "protocol/table", f, -1);
  p.table_width = h5::get<std::int32_t>(file, "protocol/table_width", f, 1).front();
  need(p.table_width > 0 && p.table.size() % static_cast<std::size_t>(p.table_width) == 0, f, "protocol/table",
       "not a whole number of rows of table_width");
  return p;
}

void check_header(hid_t file, const std::string& f, const World& w) {
  need(h5::get_attr_str(file, "schema", f) == "softgrain-checkpoint", f, "schema", "not a softgrain checkpoint");
  const int v = h5::get_attr<std::int32_t>(file, "schema_version", f);
  need(v == checkpoint_schema_version, f, "schema_version", "unsupported version " + std::to_string(v));
  const double dt = h5::get_attr<double>(file, "dt", f);
  need(dt == w.dt(), f, "dt",
       "the checkpoint ran with dt = " + std::to_string(dt) + " s, the configuration gives " +
           std::to_string(w.dt()) + " s (config.toml changed?)");
}
}  // namespace

void write_checkpoint(const World& w, const ProtocolState& p, const std::string& path) {
  std::string bytes = write_file(w, p);
  seal(bytes);
  // fsync'ed before the rename (a crash after it finds a whole file); a
  // failed write (full disk) removes PATH.tmp: the previous checkpoint stays the newest.
  write_file_atomic(path, bytes, true);
}

ProtocolState read_checkpoint(const std::string& path, World& w) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors become InputError, not HDF5 dumps
  std::error_code ec;
  need(fs::is_regular_file(path, ec), path, "", "no such checkpoint file");
  check_seal(path);
  need(H5Fis_hdf5(path.c_str()) > 0, path, "", "not an HDF5 file (truncated or damaged)");
  Id file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  need(file >= 0, path, "", "cannot open (truncated or damaged HDF5 file)");
  check_header(file, path, w);
  World t = w;  // restored on the side: a rejected file leaves w as it was
  read_bodies(file, path, t);
  read_soft_walls(file, path, t);
  t.restore(read_history(file, path, t));
  ProtocolState p = read_protocol(file, path);
  const std::uint64_t want = h5::get_attr<std::uint64_t>(file, "state_hash", path);
  need(state_hash(t) == want, path, "state_hash", "the restored state does not match its hash (damaged file)");
  w = std::move(t);
  return p;
}

CheckpointStore::CheckpointStore(std::string dir) : dir_(std::move(dir)) {}

CheckpointStore fresh_checkpoints(const RunDirectory& dir) {
  std::error_code ec;
  std::filesystem::remove_all(dir.file("checkpoints"), ec);
  if (ec) throw InputError(dir.file("checkpoints"), 0, "", "cannot remove the checkpoints of an earlier run: " + ec.message());
  return CheckpointStore(dir.file("checkpoints"));
}

std::string CheckpointStore::save(const World& w, const ProtocolState& p) const {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw std::runtime_error("cannot create " + dir_ + ": " + ec.message());
  char name[40];
  std::snprintf(name, sizeof name, "step_%012lld.h5", static_cast<long long>(w.step_count()));
  const std::string path = dir_ + "/" + name;
  write_checkpoint(w, p, path);
  const std::vector<std::string> all = files();
  for (std::size_t k = 2; k < all.size(); ++k) fs::remove(all[k], ec);
  return path;
}

std::vector<std::string> CheckpointStore::files() const {
  std::vector<std::string> v;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir_, ec)) {
    const std::string n = e.path().filename().string();
    if (n.size() == 20 && n.rfind("step_", 0) == 0 && n.substr(17) == ".h5") v.push_back(e.path().string());
  }
  std::sort(v.rbegin(), v.rend());  // zero-padded steps: newest first
  return v;
}

std::pair<std::string, ProtocolState> CheckpointStore::restore_latest(World& w, std::vector<std::string>& rejected) const {
  for (const std::string& f : files()) {
    try {
      return {f, read_checkpoint(f, w)};
    } catch (const InputError& e) {
      rejected.push_back(e.what());
      // Out of the way (kept for inspection): a damaged file with a high
      // step number must not count as one of the two newest from now on.
      std::error_code ec;
      fs::rename(f, f + ".rejected", ec);
    }
  }
  throw InputError(dir_, 0, "", rejected.empty() ? "no checkpoint to resume from"
                                                 : "no readable checkpoint (" + rejected.front() + ")");
}

std::string blow_up_stop_message(const std::string& diagnosis, const CheckpointStore& store) {
  const std::vector<std::string> kept = store.files();
  return diagnosis + "; timeseries.csv written" +
         (kept.empty() ? std::string(", no checkpoint yet") : "; the last good checkpoint " + kept.front() + " is kept");
}

std::string interrupted_message(const World& w, const std::string& checkpoint, const std::string& resume_command) {
  std::ostringstream o;
  o.precision(6);
  o << "interrupted" << (stop_signal() ? " by signal " + std::to_string(stop_signal()) : std::string())
    << " at step " << w.step_count() << " (t = " << w.time() << " s); checkpoint " << checkpoint
    << "; continue with: " << resume_command;
  return o.str();
}

}  // namespace sg
