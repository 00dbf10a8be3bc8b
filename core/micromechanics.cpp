#include "core/micromechanics.hpp"

#include "geometry/polygon.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

namespace sg {

namespace {
double ratio(double a, double b) { return b > 0 ? a / b : 0; }
}  // namespace

CoordinationStats coordination_stats(const ContactNetwork& n) {
  CoordinationStats c;
  c.grains = static_cast<int>(n.size());
  c.per_grain.assign(n.size(), 0);
  for (std::size_t i = 0; i < n.size(); ++i) (n.soft(static_cast<int>(i)) ? c.soft : c.rigid) += 1;
  for (const NetContact& k : n.contacts) {
    c.points += k.count;
    if (k.wall()) {
      ++c.wall_contacts;
      continue;
    }
    ++c.contacts;
    ++c.per_grain[k.a];
    ++c.per_grain[k.b];
    (k.patches > 1 ? c.multiple : c.single) += 1;
    if (k.type == ContactType::rigid_rigid) ++c.nc_rr;
    if (k.type == ContactType::rigid_soft) ++c.nc_rs;
    if (k.type == ContactType::soft_soft) ++c.nc_ss;
  }
  for (int ci : c.per_grain) c.np0 += ci == 0, c.np1 += ci == 1;
  c.z = ratio(2.0 * c.contacts, c.grains);
  c.z_mech = ratio(2.0 * c.contacts - c.np1, c.grains - c.np0 - c.np1);
  c.z_walls = ratio(2.0 * c.contacts + c.wall_contacts, c.grains);
  c.z_rr = ratio(2.0 * c.nc_rr, c.rigid);
  c.z_rs = ratio(2.0 * c.nc_rs, c.grains);
  c.z_ss = ratio(2.0 * c.nc_ss, c.soft);
  return c;
}

ForceShare force_share(const ContactNetwork& n) {
  ForceShare s;
  double by_type[3] = {0, 0, 0};
  int count = 0;
  double sum = 0;
  for (const NetContact& k : n.contacts) {
    if (k.wall()) continue;
    by_type[static_cast<int>(k.type)] += std::max(k.fn, 0.0);
    sum += k.fn;
    ++count;
  }
  s.total = by_type[0] + by_type[1] + by_type[2];
  s.mean = ratio(sum, count);
  s.rr = ratio(by_type[0], s.total);
  s.rs = ratio(by_type[1], s.total);
  s.ss = ratio(by_type[2], s.total);
  return s;
}

Fabric fabric_of(const std::vector<Vec2>& normals) {
  Fabric f;
  f.count = static_cast<int>(normals.size());
  if (normals.empty()) return f;
  for (const Vec2& v : normals) f.phi += v * v.transpose();
  f.phi /= static_cast<double>(normals.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(f.phi);  // ascending
  f.phi1 = es.eigenvalues()(1);
  f.phi2 = es.eigenvalues()(0);
  f.deviator = f.phi1 - f.phi2;
  const Vec2 major = es.eigenvectors().col(1);
  f.angle = std::atan2(major.y(), major.x());
  if (f.angle <= -std::numbers::pi / 2) f.angle += std::numbers::pi;
  if (f.angle > std::numbers::pi / 2) f.angle -= std::numbers::pi;
  return f;
}

bool strong_contact(double fn, double mean) { return fn > mean * (1 + 1e-9); }

void contact_normals(const ContactNetwork& n, std::vector<Vec2>& all, std::vector<Vec2>& strong,
                     std::vector<Vec2>& weak) {
  const double mean = force_share(n).mean;
  for (const NetContact& k : n.contacts) {
    if (k.wall()) continue;
    all.push_back(k.normal);
    (strong_contact(k.fn, mean) ? strong : weak).push_back(k.normal);
  }
}

FabricSet fabric(const ContactNetwork& n) {
  std::vector<Vec2> all, strong, weak;
  contact_normals(n, all, strong, weak);
  FabricSet s;
  s.all = fabric_of(all);
  s.strong = fabric_of(strong);
  s.weak = fabric_of(weak);
  s.strong_fraction = ratio(static_cast<double>(strong.size()), static_cast<double>(all.size()));
  return s;
}

ForcePdf force_pdf(const ContactNetwork& n, double bin) {
  ForcePdf p;
  p.bin = bin;
  const double mean = force_share(n).mean;
  std::vector<double> r;
  for (const NetContact& k : n.contacts)
    if (!k.wall() && mean > 0) r.push_back(std::max(k.fn, 0.0) / mean);
  if (r.empty()) return p;
  p.max_ratio = *std::max_element(r.begin(), r.end());
  // Bins centred on k w, so that a spike at fn = <fn> (k = 1 / w) does not
  // straddle an edge; bin 0 is [0, w/2), half as wide.
  auto index = [bin](double x) { return static_cast<std::size_t>(std::floor(x / bin + 0.5)); };
  p.density.assign(index(p.max_ratio) + 1, 0.0);
  for (double x : r) {
    const std::size_t k = index(x);
    p.density[k] += 1.0 / (r.size() * (k == 0 ? 0.5 * bin : bin));
  }
  return p;
}

Stress love_weber(const ContactNetwork& n, Vec2 lo, Vec2 hi) {
  Stress s;
  s.lo = lo;
  s.hi = hi;
  auto inside = [&](int i) {
    return n.x[i].x() >= lo.x() && n.x[i].x() <= hi.x() && n.x[i].y() >= lo.y() && n.x[i].y() <= hi.y();
  };
  Eigen::Matrix2d M = Eigen::Matrix2d::Zero();
  for (const NetContact& k : n.contacts) {
    const bool in_a = inside(k.a), in_b = k.b >= 0 && inside(k.b);
    for (int q = k.first; q < k.first + k.count; ++q) {
      const NetPoint& p = n.points[q];
      if (in_a) M += p.force * (p.point - n.x[k.a]).transpose();
      if (in_b) M -= p.force * (p.point - n.x[k.b]).transpose();
    }
  }
  for (std::size_t i = 0; i < n.size(); ++i) s.grains += inside(static_cast<int>(i));
  const double area = (hi - lo).prod();
  if (area > 0) s.sigma = -0.5 * (M + M.transpose()) / area;
  return s;
}

Container container(const ContactNetwork& n) {
  Container c;
  double lid_y = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < n.walls.size(); ++k) {
    const NetWall& w = n.walls[k];
    const int i = static_cast<int>(k);
    if (w.normal.x() > 0.99) c.left = i, c.x0 = w.a.x();
    if (w.normal.x() < -0.99) c.right = i, c.x1 = w.a.x();
    if (w.normal.y() > 0.99) c.base = i, c.y0 = w.a.y();
    if (w.normal.y() < -0.99 && w.a.y() < lid_y) c.top = i, lid_y = w.a.y();
  }
  c.found = c.left >= 0 && c.right >= 0 && c.base >= 0 && c.x1 > c.x0;
  c.lid = c.top >= 0;
  if (c.lid) {
    c.y1 = lid_y;
  } else {
    c.y1 = -std::numeric_limits<double>::infinity();
    for (const Vec2& p : n.contour) c.y1 = std::max(c.y1, p.y());
  }
  if (!c.found) {  // no box: the grains' extent
    c.x0 = c.y0 = std::numeric_limits<double>::infinity();
    c.x1 = c.y1 = -std::numeric_limits<double>::infinity();
    for (const Vec2& p : n.contour) {
      c.x0 = std::min(c.x0, p.x()), c.x1 = std::max(c.x1, p.x());
      c.y0 = std::min(c.y0, p.y()), c.y1 = std::max(c.y1, p.y());
    }
  }
  return c;
}

WallStress wall_stress(const ContactNetwork& n, const Container& c) {
  WallStress s;
  if (!c.found) return s;
  const double width = c.x1 - c.x0, height = c.y1 - c.y0;
  const double fv = c.lid ? n.walls[c.top].force.y() : -n.walls[c.base].force.y();
  s.sigma_v = std::max(0.0, fv) / width;
  const double fh = 0.5 * (std::abs(n.walls[c.left].force.x()) + std::abs(n.walls[c.right].force.x()));
  s.sigma_h = ratio(fh, height);
  s.k0 = ratio(s.sigma_h, s.sigma_v);
  return s;
}

void central_window(const Container& c, double margin, Vec2& lo, Vec2& hi) {
  lo = Vec2(c.x0 + margin, c.y0 + margin);
  hi = Vec2(c.x1 - margin, c.y1 - margin);
  if (hi.x() <= lo.x() || hi.y() <= lo.y()) lo = hi = 0.5 * (Vec2(c.x0, c.y0) + Vec2(c.x1, c.y1));
}

Spin spin(const ContactNetwork& n) {
  Spin s;
  double rigid_sq = 0, soft_sq = 0;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const double w = std::abs(n.omega[i]);
    if (n.soft(static_cast<int>(i))) {
      ++s.soft, s.soft_mean_abs += w, soft_sq += w * w, s.soft_max_abs = std::max(s.soft_max_abs, w);
    } else {
      ++s.rigid, s.rigid_mean_abs += w, rigid_sq += w * w, s.rigid_max_abs = std::max(s.rigid_max_abs, w);
    }
  }
  s.rigid_mean_abs = ratio(s.rigid_mean_abs, s.rigid);
  s.soft_mean_abs = ratio(s.soft_mean_abs, s.soft);
  s.rigid_rms = std::sqrt(ratio(rigid_sq, s.rigid));
  s.soft_rms = std::sqrt(ratio(soft_sq, s.soft));
  return s;
}

std::vector<double> contact_length_per_grain(const ContactNetwork& n) {
  std::vector<double> L(n.size(), 0.0);
  for (const NetContact& k : n.contacts) {
    L[k.a] += k.length;
    if (k.b >= 0) L[k.b] += k.length;
  }
  return L;
}

GrainShape grain_shape(const ContactNetwork& n, int i, const std::vector<double>& contact_length) {
  GrainShape g;
  g.area_change = ratio(n.area_now[i], n.area[i]) - 1;
  g.contact_length = contact_length[i];
  const geom::Contour ring(n.contour.begin() + n.contour_start[i], n.contour.begin() + n.contour_start[i + 1]);
  if (ring.size() < 3) return g;
  const geom::PolygonProps p = geom::polygon_props(ring);
  Eigen::Matrix2d I;
  I << p.Ixx, -p.Ixy, -p.Ixy, p.Iyy;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(I);
  g.aspect_ratio = es.eigenvalues()(0) > 0 ? std::sqrt(es.eigenvalues()(1) / es.eigenvalues()(0)) : 1;
  return g;
}

SoftDeformation soft_deformation(const ContactNetwork& n) {
  SoftDeformation s;
  const std::vector<double> L = contact_length_per_grain(n);
  s.area_change_min = 0;
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n.soft(static_cast<int>(i))) continue;
    const GrainShape g = grain_shape(n, static_cast<int>(i), L);
    s.area_change_min = s.count == 0 ? g.area_change : std::min(s.area_change_min, g.area_change);
    ++s.count;
    s.area_change_mean += g.area_change;
    s.contact_length_mean += g.contact_length;
    s.aspect_ratio_mean += g.aspect_ratio;
    s.aspect_ratio_max = std::max(s.aspect_ratio_max, g.aspect_ratio);
  }
  s.area_change_mean = ratio(s.area_change_mean, s.count);
  s.contact_length_mean = ratio(s.contact_length_mean, s.count);
  s.aspect_ratio_mean = ratio(s.aspect_ratio_mean, s.count);
  return s;
}

double median_diameter(const ContactNetwork& n) {
  std::vector<double> d;
  for (double a : n.area) d.push_back(std::sqrt(4 * a / std::numbers::pi));
  if (d.empty()) return 0;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

Micromechanics micromechanics(const ContactNetwork& n, double pdf_bin) {
  Micromechanics m;
  m.coordination = coordination_stats(n);
  m.share = force_share(n);
  m.fabric = fabric(n);
  m.pdf = force_pdf(n, pdf_bin);
  m.box = container(n);
  m.walls = wall_stress(n, m.box);
  m.d50 = median_diameter(n);
  m.lw_all = love_weber(n, {m.box.x0, m.box.y0}, {m.box.x1, m.box.y1});
  Vec2 lo, hi;
  central_window(m.box, m.d50, lo, hi);
  m.lw_window = love_weber(n, lo, hi);
  m.spin = spin(n);
  m.soft = soft_deformation(n);
  return m;
}

std::string micro_csv_header() {
  return ",z_mech,z_walls,z_rr,z_rs,z_ss,contact_points,multiple_contacts,share_rr,share_rs,share_ss,"
         "fabric_dev,fabric_dev_strong,fabric_angle_strong_rad,K0_love_weber,spin_rigid_rad_per_s,"
         "spin_soft_rad_per_s,soft_area_change,soft_aspect_ratio";
}

std::string micro_csv_blank() {
  std::string row;
  for (char ch : micro_csv_header())
    if (ch == ',') row += ",nan";
  return row;
}

std::string micro_csv_row(const Micromechanics& m) {
  const CoordinationStats& c = m.coordination;
  std::ostringstream o;
  o.precision(9);
  o << ',' << c.z_mech << ',' << c.z_walls << ',' << c.z_rr << ',' << c.z_rs << ',' << c.z_ss << ',' << c.points
    << ',' << c.multiple << ',' << m.share.rr << ',' << m.share.rs << ',' << m.share.ss << ','
    << m.fabric.all.deviator << ',' << m.fabric.strong.deviator << ',' << m.fabric.strong.angle << ','
    << m.lw_window.k0() << ',' << m.spin.rigid_mean_abs << ',' << m.spin.soft_mean_abs << ','
    << m.soft.area_change_mean << ',' << m.soft.aspect_ratio_mean;
  return o.str();
}

}  // namespace sg
