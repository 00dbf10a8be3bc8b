#include "core/snapshot.hpp"

#include "core/h5io.hpp"
#include "core/run_output.hpp"
#include "geometry/input_error.hpp"

#include <hdf5.h>

#include <cstdio>
#include <stdexcept>

namespace sg {
namespace {

// The writer helpers of core/h5io (RAII ids, untimed groups and datasets:
// the same state gives byte-identical files).
using h5::Id;
using h5::attr;
using h5::attr_str;
using h5::put;
using h5::put_xy;

void write_bodies(const World& w, hid_t file) {
  Id g(h5::create_group(file, "bodies"), H5Gclose);
  const Bodies& b = w.bodies();
  std::vector<std::uint8_t> kind;
  std::vector<double> area;
  for (std::size_t i = 0; i < b.size(); ++i) {
    kind.push_back(static_cast<std::uint8_t>(b.kind[i]));
    area.push_back(w.area(static_cast<int>(i)));
  }
  put(g, "kind", kind);
  put(g, "shape", b.shape);
  put(g, "material", b.material);
  put_xy(g, "position", b.x);
  put_xy(g, "velocity", b.v);
  put(g, "angle", b.theta);
  put(g, "omega", b.omega);
  put(g, "mass", b.mass);
  put(g, "inertia", b.inertia);
  put(g, "area", area);
}

void write_contours(const World& w, hid_t file) {
  Id g(h5::create_group(file, "contours"), H5Gclose);
  std::vector<std::int64_t> off{0};
  std::vector<Vec2> xy;
  for (std::size_t i = 0; i < w.bodies().size(); ++i) {
    const int n = w.node_count(static_cast<int>(i));
    xy.insert(xy.end(), w.nodes(static_cast<int>(i)), w.nodes(static_cast<int>(i)) + n);
    off.push_back(off.back() + n);
  }
  put(g, "offset", off);
  put_xy(g, "xy", xy);
}

void write_shapes(const World& w, hid_t file) {
  Id g(h5::create_group(file, "shapes"), H5Gclose);
  std::vector<std::int64_t> off{0};
  std::vector<Vec2> xy;
  std::vector<double> radius;
  for (const RigidShape& s : w.shapes()) {
    xy.insert(xy.end(), s.outline.begin(), s.outline.end());
    off.push_back(static_cast<std::int64_t>(xy.size()));
    radius.push_back(s.disk_radius);
  }
  put(g, "offset", off);
  put_xy(g, "outline", xy);
  put(g, "disk_radius", radius);
}

// Soft grains: their nodal parameters and velocities (the field, for a
// restart or a stress plot) and the material of each soft shape.
void write_soft(const World& w, hid_t file) {
  Id g(h5::create_group(file, "soft"), H5Gclose);
  const SoftBodies& s = w.soft();
  std::vector<std::int64_t> off(s.node_start.begin(), s.node_start.end());
  put(g, "body", s.body);
  put(g, "shape", s.shape);
  put(g, "node_offset", off);
  put_xy(g, "p", s.p);
  put_xy(g, "v", s.v);
  std::vector<double> E, nu, rho, h;
  for (const SoftShape& sh : w.soft_shapes()) {
    E.push_back(sh.model->material().E);
    nu.push_back(sh.model->material().nu);
    rho.push_back(sh.model->material().density);
    h.push_back(sh.model->spacing());
  }
  Id gs(h5::create_group(file, "soft_shapes"), H5Gclose);
  put(gs, "E", E);
  put(gs, "nu", nu);
  put(gs, "density", rho);
  put(gs, "node_spacing", h);
}

void write_walls(const World& w, hid_t file) {
  Id g(h5::create_group(file, "walls"), H5Gclose);
  std::vector<Vec2> a, b, n, v, f;
  for (const Wall& wl : w.walls()) {
    a.push_back(wl.a), b.push_back(wl.b), n.push_back(wl.normal);
    v.push_back(wl.velocity), f.push_back(wl.force);
  }
  put_xy(g, "a", a);
  put_xy(g, "b", b);
  put_xy(g, "normal", n);
  put_xy(g, "velocity", v);
  put_xy(g, "force", f);
}

void write_contacts(const World& w, hid_t file) {
  Id g(h5::create_group(file, "contacts"), H5Gclose);
  std::vector<std::int32_t> a, b, npts, node, pass;
  std::vector<Vec2> force, cpoint, cnormal, point, normal, pforce;
  std::vector<double> depth, fn;
  std::vector<std::int64_t> pair_of_point;
  for (const PairState& p : w.pairs()) {
    if (p.points.empty()) continue;
    Vec2 F(0, 0), P(0, 0), N(0, 0);
    for (const ContactPoint& c : p.points) {
      F += c.fn * c.normal + c.ft;
      N += c.fn * c.normal;
      P += c.point;
      pair_of_point.push_back(static_cast<std::int64_t>(a.size()));
      point.push_back(c.point), normal.push_back(c.normal), depth.push_back(c.depth);
      fn.push_back(c.fn), pforce.push_back(c.fn * c.normal + c.ft);
      node.push_back(c.node), pass.push_back(c.pass);
    }
    a.push_back(p.id.a), b.push_back(p.id.b), npts.push_back(static_cast<std::int32_t>(p.points.size()));
    force.push_back(F);
    cpoint.push_back(P / static_cast<double>(p.points.size()));
    cnormal.push_back(N.norm() > 0 ? Vec2(N.normalized()) : p.points.front().normal);
  }
  put(g, "body_a", a);
  put(g, "body_b", b);
  put(g, "point_count", npts);
  put_xy(g, "force", force);
  put_xy(g, "point", cpoint);
  put_xy(g, "normal", cnormal);
  Id gp(h5::create_group(file, "contact_points"), H5Gclose);
  put(gp, "contact", pair_of_point);
  put(gp, "node", node);
  put(gp, "pass", pass);
  put_xy(gp, "point", point);
  put_xy(gp, "normal", normal);
  put(gp, "depth", depth);
  put(gp, "fn", fn);
  put_xy(gp, "force", pforce);
}
}  // namespace

void write_snapshot(const World& w, const std::string& path) {
  std::string bytes;
  {
    h5::MemoryFile file;  // HDF5 never meets the disk (core/h5io.hpp)
    attr_str(file, "schema", "softgrain-snapshot");
    attr<std::int32_t>(file, "schema_version", snapshot_schema_version);
    attr_str(file, "softgrain_version", SOFTGRAIN_VERSION);
    attr<double>(file, "time", w.time());
    attr<std::int64_t>(file, "step", w.step_count());
    attr<double>(file, "dt", w.dt());
    write_bodies(w, file);
    write_contours(w, file);
    write_shapes(w, file);
    write_soft(w, file);
    write_walls(w, file);
    write_contacts(w, file);
    bytes = file.image();
  }
  // A full disk: no half-written file under any name, an older `path` kept.
  write_file_atomic(path, bytes);
}

namespace {
template <class T>
std::vector<T> get(hid_t file, const std::string& path, const std::string& fname, int cols) {
  if (H5Lexists(file, path.substr(0, path.find('/')).c_str(), H5P_DEFAULT) <= 0 ||
      H5Lexists(file, path.c_str(), H5P_DEFAULT) <= 0)
    throw InputError(fname, 0, path, "missing dataset");
  Id set(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose);
  Id space(H5Dget_space(set), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space);
  hsize_t dims[2] = {0, 1};
  if (rank < 1 || rank > 2) throw InputError(fname, 0, path, "unexpected rank");
  H5Sget_simple_extent_dims(space, dims, nullptr);
  if ((cols > 1 && (rank != 2 || dims[1] != static_cast<hsize_t>(cols))) || (cols == 1 && rank != 1))
    throw InputError(fname, 0, path, "unexpected shape");
  // A damaged header may claim any size: the bytes must be in the file
  // before memory is set aside for them (fuzz_snapshot found a 17 GB ask).
  const hsize_t count = dims[0] * (rank == 2 ? dims[1] : 1);
  Id ftype(H5Dget_type(set), H5Tclose);
  if (dims[0] > (hsize_t(1) << 40) || count * H5Tget_size(ftype) > H5Dget_storage_size(set))
    h5::fail(fname, path, "truncated or damaged dataset");  // out of line: GCC 12 -Wrestrict
  std::vector<T> v(count);
  if (!v.empty() && H5Dread(set, h5::type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    throw InputError(fname, 0, path, "cannot read");
  return v;
}

std::vector<Vec2> get_xy(hid_t file, const std::string& path, const std::string& fname) {
  const std::vector<double> f = get<double>(file, path, fname, 2);
  std::vector<Vec2> v(f.size() / 2);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = Vec2(f[2 * i], f[2 * i + 1]);
  return v;
}

// contacts/ (pair resultants: pictures, force chains) and contact_points/
// (micromechanics), checked against the bodies and walls.
void read_contacts(hid_t file, const std::string& path, SnapshotData& s) {
  s.has_contacts = true;
  s.contact_a = get<std::int32_t>(file, "contacts/body_a", path, 1);
  s.contact_b = get<std::int32_t>(file, "contacts/body_b", path, 1);
  s.contact_force = get_xy(file, "contacts/force", path);
  s.contact_point = get_xy(file, "contacts/point", path);
  s.contact_normal = get_xy(file, "contacts/normal", path);
  s.point_contact = get<std::int64_t>(file, "contact_points/contact", path, 1);
  s.point_node = get<std::int32_t>(file, "contact_points/node", path, 1);
  s.point_pass = get<std::int32_t>(file, "contact_points/pass", path, 1);
  s.point_xy = get_xy(file, "contact_points/point", path);
  s.point_normal = get_xy(file, "contact_points/normal", path);
  s.point_force = get_xy(file, "contact_points/force", path);
  s.point_depth = get<double>(file, "contact_points/depth", path, 1);
  s.point_fn = get<double>(file, "contact_points/fn", path, 1);
  const std::size_t c = s.contact_a.size(), p = s.point_contact.size();
  if (s.contact_b.size() != c || s.contact_force.size() != c || s.contact_point.size() != c ||
      s.contact_normal.size() != c)
    throw InputError(path, 0, "contacts", "inconsistent array sizes");
  if (s.point_node.size() != p || s.point_pass.size() != p || s.point_xy.size() != p ||
      s.point_normal.size() != p || s.point_force.size() != p || s.point_depth.size() != p || s.point_fn.size() != p)
    throw InputError(path, 0, "contact_points", "inconsistent array sizes");
  const auto n = static_cast<std::int32_t>(s.kind.size()), walls = static_cast<std::int32_t>(s.wall_a.size());
  for (std::size_t k = 0; k < c; ++k)
    if (s.contact_a[k] < 0 || s.contact_a[k] >= n || s.contact_b[k] >= n || s.contact_b[k] < -walls)
      throw InputError(path, 0, "contacts/body_a", std::string("contact ").append(std::to_string(k)).append(" names no body or wall"));
  for (std::size_t k = 0; k < p; ++k)
    if (s.point_contact[k] < 0 || s.point_contact[k] >= static_cast<std::int64_t>(c) ||
        (k > 0 && s.point_contact[k] < s.point_contact[k - 1]))
      throw InputError(path, 0, "contact_points/contact", "not a sorted row index into contacts/");
}
}  // namespace

SnapshotData read_snapshot(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors become InputError, not HDF5 dumps
  if (H5Fis_hdf5(path.c_str()) <= 0) throw InputError(path, 0, "", "not an HDF5 file");
  Id file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (file < 0) throw InputError(path, 0, "", "cannot open snapshot");
  SnapshotData s;
  if (H5Aexists(file, "schema_version") <= 0) throw InputError(path, 0, "schema_version", "missing attribute");
  {
    Id a(H5Aopen(file, "schema_version", H5P_DEFAULT), H5Aclose);
    H5Aread(a, H5T_NATIVE_INT32, &s.schema_version);
  }
  if (s.schema_version != snapshot_schema_version)
    throw InputError(path, 0, "schema_version", "unsupported version " + std::to_string(s.schema_version));
  if (H5Aexists(file, "time") > 0) {
    Id a(H5Aopen(file, "time", H5P_DEFAULT), H5Aclose);
    H5Aread(a, H5T_NATIVE_DOUBLE, &s.time);
  }
  if (H5Aexists(file, "step") > 0) {
    Id a(H5Aopen(file, "step", H5P_DEFAULT), H5Aclose);
    H5Aread(a, H5T_NATIVE_INT64, &s.step);
  }
  s.kind = get<std::uint8_t>(file, "bodies/kind", path, 1);
  s.position = get_xy(file, "bodies/position", path);
  s.velocity = get_xy(file, "bodies/velocity", path);
  s.angle = get<double>(file, "bodies/angle", path, 1);
  s.omega = get<double>(file, "bodies/omega", path, 1);
  s.area = get<double>(file, "bodies/area", path, 1);
  s.mass = get<double>(file, "bodies/mass", path, 1);
  s.contour_offset = get<std::int64_t>(file, "contours/offset", path, 1);
  s.contour = get_xy(file, "contours/xy", path);
  s.wall_a = get_xy(file, "walls/a", path);
  s.wall_b = get_xy(file, "walls/b", path);
  s.material = get<std::int32_t>(file, "bodies/material", path, 1);
  s.wall_normal = get_xy(file, "walls/normal", path);
  s.wall_force = get_xy(file, "walls/force", path);
  const std::size_t n = s.kind.size();
  if (s.position.size() != n || s.velocity.size() != n || s.angle.size() != n || s.area.size() != n ||
      s.omega.size() != n || s.mass.size() != n || s.material.size() != n ||
      s.contour_offset.size() != n + 1 || s.wall_a.size() != s.wall_b.size() ||
      s.wall_normal.size() != s.wall_a.size() || s.wall_force.size() != s.wall_a.size())
    throw InputError(path, 0, "bodies", "inconsistent array sizes");
  for (std::size_t i = 0; i < n; ++i)
    if (s.contour_offset[i] > s.contour_offset[i + 1] || s.contour_offset[i] < 0)
      throw InputError(path, 0, "contours/offset", "not monotone");
  if (s.contour_offset.back() != static_cast<std::int64_t>(s.contour.size()))
    throw InputError(path, 0, "contours/offset", "does not match contours/xy");
  if (H5Lexists(file, "soft", H5P_DEFAULT) > 0) {
    s.soft_body = get<std::int32_t>(file, "soft/body", path, 1);
    s.soft_shape = get<std::int32_t>(file, "soft/shape", path, 1);
    s.soft_offset = get<std::int64_t>(file, "soft/node_offset", path, 1);
    s.soft_p = get_xy(file, "soft/p", path);
    s.soft_v = get_xy(file, "soft/v", path);
    if (s.soft_offset.size() != s.soft_body.size() + 1 || s.soft_shape.size() != s.soft_body.size() ||
        s.soft_v.size() != s.soft_p.size() ||
        s.soft_offset.back() != static_cast<std::int64_t>(s.soft_p.size()))
      throw InputError(path, 0, "soft/node_offset", "does not match soft/body and soft/p");
    for (std::int32_t b : s.soft_body)
      if (b < 0 || static_cast<std::size_t>(b) >= n || s.kind[b] != static_cast<std::uint8_t>(BodyKind::soft))
        throw InputError(path, 0, "soft/body", "not the index of a soft body");
  }
  if (H5Lexists(file, "contacts", H5P_DEFAULT) > 0) read_contacts(file, path, s);
  return s;
}

}  // namespace sg
