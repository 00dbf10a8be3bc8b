#include "core/vtk_output.hpp"

#include "core/deposition.hpp"
#include "core/run_output.hpp"
#include "geometry/input_error.hpp"
#include "meshfree/soft_fields.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

namespace sg {
namespace fs = std::filesystem;
namespace {

// Per-point values: contour nodes first, then two points per contact and per wall.
struct PointFields {
  std::vector<Vec2> xy, velocity;
  std::vector<mf::RingInvariants> soft;
};

// Rigid contour nodes move with the body (v + omega x r); soft ring points
// with the interpolated field, and carry its stress and strain.
void contour_points(const SnapshotData& s, const SoftModels& m, PointFields& f) {
  f.xy = s.contour;
  f.velocity.resize(s.contour.size());
  f.soft.assign(s.contour.size(), mf::RingInvariants{});
  for (std::size_t i = 0; i < s.kind.size(); ++i)
    for (std::int64_t k = s.contour_offset[i]; k < s.contour_offset[i + 1]; ++k) {
      const Vec2 r = s.contour[k] - s.position[i];
      f.velocity[k] = s.velocity[i] + s.omega[i] * Vec2(-r.y(), r.x());
    }
  for (std::size_t g = 0; g < s.soft_body.size(); ++g) {
    const int i = s.soft_body[g];
    const std::int64_t c0 = s.contour_offset[i], n = s.contour_offset[i + 1] - c0;
    if (static_cast<std::size_t>(s.soft_shape[g]) >= m.size() || !m[s.soft_shape[g]]) continue;
    const mf::SoftModel& model = *m[s.soft_shape[g]];
    if (model.boundary_count() != n || model.nodes() != s.soft_offset[g + 1] - s.soft_offset[g])
      throw InputError("soft/node_offset", 0, "", "soft grain " + std::to_string(g) + " does not match its model");
    const Vec2* p = &s.soft_p[s.soft_offset[g]];
    model.interpolate_ring(&s.soft_v[s.soft_offset[g]], &f.velocity[c0]);
    const std::vector<mf::RingInvariants> inv = mf::ring_invariants(model, p);
    std::copy(inv.begin(), inv.end(), f.soft.begin() + c0);
  }
}

struct CellFields {
  std::vector<int> type, id, other, kind, material;
  std::vector<Vec2> velocity, force, normal;
  std::vector<double> omega, angle, area, fn, ft;
  void add(int t, int i, int o) {
    type.push_back(t), id.push_back(i), other.push_back(o);
    kind.push_back(-1), material.push_back(-1);
    velocity.emplace_back(0, 0), force.emplace_back(0, 0), normal.emplace_back(0, 0);
    omega.push_back(0), angle.push_back(0), area.push_back(0), fn.push_back(0), ft.push_back(0);
  }
};

class Writer {
 public:
  explicit Writer(std::ostringstream& o) : o_(o) { o_.precision(10); }
  void scalars(const char* type, const char* name, const auto& v) {
    o_ << "<DataArray type=\"" << type << "\" Name=\"" << name << "\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < v.size(); ++i) o_ << v[i] << (i % 12 == 11 ? '\n' : ' ');
    o_ << "\n</DataArray>\n";
  }
  // 2D vectors as VTK's three components (z = 0).
  void vectors(const char* name, const std::vector<Vec2>& v) {
    o_ << "<DataArray type=\"Float64\"" << (name ? std::string(" Name=\"") + name + "\"" : std::string())
       << " NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < v.size(); ++i) o_ << v[i].x() << ' ' << v[i].y() << " 0" << (i % 4 == 3 ? '\n' : ' ');
    o_ << "\n</DataArray>\n";
  }

 private:
  std::ostringstream& o_;
};

void write_point_data(Writer& w, const PointFields& f) {
  std::vector<double> p, q, J, g;
  for (const mf::RingInvariants& r : f.soft)
    p.push_back(r.pressure), q.push_back(r.shear), J.push_back(r.area_ratio), g.push_back(r.shear_strain);
  w.vectors("velocity", f.velocity);
  w.scalars("Float64", "soft_pressure", p);
  w.scalars("Float64", "soft_shear_stress", q);
  w.scalars("Float64", "soft_area_ratio", J);
  w.scalars("Float64", "soft_shear_strain", g);
}

void write_cell_data(Writer& w, const CellFields& c) {
  w.scalars("Int32", "cell_type", c.type);
  w.scalars("Int32", "body_id", c.id);
  w.scalars("Int32", "other_id", c.other);
  w.scalars("Int32", "kind", c.kind);
  w.scalars("Int32", "material", c.material);
  w.vectors("body_velocity", c.velocity);
  w.scalars("Float64", "omega", c.omega);
  w.scalars("Float64", "rotation", c.angle);
  w.scalars("Float64", "area", c.area);
  w.vectors("force", c.force);
  w.vectors("normal", c.normal);
  w.scalars("Float64", "normal_force", c.fn);
  w.scalars("Float64", "tangential_force", c.ft);
}

// Contacts and walls (lines) then grains (polygons): VTK's cell order.
void build_cells(const SnapshotData& s, PointFields& f, CellFields& c, std::vector<std::int64_t>& line_conn,
                 std::vector<std::int64_t>& poly_conn, std::vector<std::int64_t>& poly_off) {
  auto point = [&](const Vec2& x) {
    f.xy.push_back(x), f.velocity.emplace_back(0, 0), f.soft.emplace_back();
    return static_cast<std::int64_t>(f.xy.size() - 1);
  };
  for (std::size_t k = 0; k < s.contact_a.size(); ++k) {
    const int a = s.contact_a[k], b = s.contact_b[k];
    line_conn.push_back(point(s.position[a]));
    line_conn.push_back(point(b >= 0 ? s.position[b] : s.contact_point[k]));
    c.add(1, a, b);
    const Vec2 F = s.contact_force[k], n = s.contact_normal[k];
    c.force.back() = F, c.normal.back() = n;
    c.fn.back() = F.dot(n), c.ft.back() = (F - F.dot(n) * n).norm();
  }
  for (std::size_t k = 0; k < s.wall_a.size(); ++k) {
    line_conn.push_back(point(s.wall_a[k]));
    line_conn.push_back(point(s.wall_b[k]));
    c.add(2, static_cast<int>(k), -1);
  }
  for (std::size_t i = 0; i < s.kind.size(); ++i) {
    for (std::int64_t k = s.contour_offset[i]; k < s.contour_offset[i + 1]; ++k) poly_conn.push_back(k);
    poly_off.push_back(static_cast<std::int64_t>(poly_conn.size()));
    c.add(0, static_cast<int>(i), -1);
    c.kind.back() = s.kind[i], c.material.back() = s.material[i];
    c.velocity.back() = s.velocity[i], c.omega.back() = s.omega[i];
    c.angle.back() = s.angle[i], c.area.back() = s.area[i];
  }
}
}  // namespace

SoftModels soft_models(const World& w) {
  SoftModels m;
  for (const SoftShape& s : w.soft_shapes()) m.push_back(s.model);
  return m;
}

std::string vtp_text(const SnapshotData& s, const SoftModels& m) {
  PointFields f;
  contour_points(s, m, f);
  CellFields c;
  std::vector<std::int64_t> line_conn, poly_conn, poly_off, line_off;
  build_cells(s, f, c, line_conn, poly_conn, poly_off);
  for (std::size_t k = 2; k <= line_conn.size(); k += 2) line_off.push_back(static_cast<std::int64_t>(k));
  std::ostringstream o;
  Writer w(o);
  o << "<?xml version=\"1.0\"?>\n<!-- softgrain " << SOFTGRAIN_VERSION << ": snapshot at t = " << s.time
    << " s, step " << s.step << "; SI units (docs/vtk_output.md) -->\n"
    << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<PolyData>\n"
    << "<FieldData>\n<DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">" << s.time
    << "</DataArray>\n</FieldData>\n"
    << "<Piece NumberOfPoints=\"" << f.xy.size() << "\" NumberOfVerts=\"0\" NumberOfLines=\"" << line_off.size()
    << "\" NumberOfStrips=\"0\" NumberOfPolys=\"" << poly_off.size() << "\">\n<PointData Vectors=\"velocity\">\n";
  write_point_data(w, f);
  o << "</PointData>\n<CellData Scalars=\"cell_type\">\n";
  write_cell_data(w, c);
  o << "</CellData>\n<Points>\n";
  w.vectors(nullptr, f.xy);
  o << "</Points>\n<Lines>\n";
  w.scalars("Int64", "connectivity", line_conn);
  w.scalars("Int64", "offsets", line_off);
  o << "</Lines>\n<Polys>\n";
  w.scalars("Int64", "connectivity", poly_conn);
  w.scalars("Int64", "offsets", poly_off);
  o << "</Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  return o.str();
}

std::string pvd_text(const std::vector<PvdEntry>& e) {
  std::ostringstream o;
  o.precision(17);
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
    << "<Collection>\n";
  for (const PvdEntry& d : e)
    o << "<DataSet timestep=\"" << d.time << "\" group=\"\" part=\"0\" file=\"" << d.file << "\"/>\n";
  o << "</Collection>\n</VTKFile>\n";
  return o.str();
}

VtkSeries::VtkSeries(std::string dir, SoftModels m) : dir_(std::move(dir)), models_(std::move(m)) {
  fs::create_directories(dir_);
}

void VtkSeries::add(const std::string& snapshot_path) {
  const SnapshotData s = read_snapshot(snapshot_path);
  const std::string name = fs::path(snapshot_path).stem().string() + ".vtp";
  write_file_atomic(dir_ + "/" + name, vtp_text(s, models_));
  entries_.push_back({s.time, name});
  write_file_atomic(dir_ + "/series.pvd", pvd_text(entries_));
}

ExportResult export_vtk(const std::string& run_dir, const std::string& model_dir, bool force) {
  const fs::path snaps = fs::path(run_dir) / "snapshots";
  if (!fs::is_directory(snaps)) throw InputError(snaps.string(), 0, "", "no snapshots/ directory: not a run directory");
  std::vector<std::string> files;
  for (const fs::directory_entry& e : fs::directory_iterator(snaps))
    if (e.path().extension() == ".h5") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw InputError(snaps.string(), 0, "", "no snapshots (*.h5)");
  const std::string out = (fs::path(run_dir) / "vtk").string();
  if (fs::exists(out) && !force) throw InputError(out, 0, "", "exists (use --force to overwrite)");
  SoftModels models;
  if (!read_snapshot(files.front()).soft_body.empty()) {
    const std::string cfg = (fs::path(model_dir) / "config.toml").string();
    if (!fs::exists(cfg)) throw InputError(cfg, 0, "", "missing: soft grains need the deposition config for their model");
    models = soft_models(build_deposition(read_deposition_config(cfg)));
  }
  const std::string tmp = out + ".tmp-" + std::to_string(getpid());
  fs::remove_all(tmp);
  try {
    VtkSeries series(tmp, models);
    for (const std::string& f : files) series.add(f);
  } catch (...) {
    fs::remove_all(tmp);  // no half-written vtk/
    throw;
  }
  fs::remove_all(out);
  fs::rename(tmp, out);
  return {static_cast<int>(files.size()), out};
}

}  // namespace sg
