// Micromechanics on hand-built configurations with known answers (issue 6):
// square and hexagonal lattices of discs, a non-convex grain touching a bar
// at two places, a rattler, and the contact-type formulas of seed 003.
// Every lattice is evaluated at its first step from rest without gravity:
// each disc contact then carries exactly k_n L delta (no dashpot, no
// tangential spring yet), so the answers are exact.
#include "core/micromechanics.hpp"
#include "core/snapshot.hpp"
#include "geometry/contour.hpp"
#include "geometry/polygon.hpp"
#include "support/scenes.hpp"

#include <Eigen/LU>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

namespace sg {
namespace {

constexpr double r = 0.01;      // [m] disc radius
constexpr double kn = 1e9;      // [Pa/m]
const ContactParams params{kn, kn, 0.5, 0.7};

World flat_world() { return test::make_world(params, {0, 0}); }

// Runs the first step and returns the network of that state.
ContactNetwork first_step(World& w) {
  w.initialise();
  w.step();
  return contact_network(w);
}

// n x n discs on a square lattice, overlaps dh (horizontal) and dv
// (vertical) [m] with each other and with the four walls of a box.
struct SquareLattice {
  int n;
  double dh, dv, W = 0, H = 0;
  World w = flat_world();
  SquareLattice(int n_, double dh_, double dv_) : n(n_), dh(dh_), dv(dv_) {
    const int disk = w.add_disk_shape(r);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) w.add_body(disk, 0, {r - dh + i * (2 * r - dh), r - dv + j * (2 * r - dv)}, 0);
    W = 2 * (r - dh) + (n - 1) * (2 * r - dh);
    H = 2 * (r - dv) + (n - 1) * (2 * r - dv);
    test::add_box(w, W, H);
  }
  double force(double delta) const { return kn * w.settings().node_spacing * delta; }  // [N/m]
};

TEST(Micromechanics, SquareLatticeUnderIsotropicLoad) {
  SquareLattice L(6, 1e-4, 1e-4);
  const ContactNetwork net = first_step(L.w);
  const Micromechanics m = micromechanics(net);
  const CoordinationStats& c = m.coordination;
  const int n = L.n;
  EXPECT_EQ(c.contacts, 2 * n * (n - 1));
  EXPECT_EQ(c.wall_contacts, 4 * n);
  EXPECT_EQ(c.single, c.contacts);  // discs: one point each
  EXPECT_EQ(c.points, c.contacts + c.wall_contacts);
  EXPECT_DOUBLE_EQ(c.z, 4.0 * (n - 1) / n);   // boundary discs miss their wall neighbours
  EXPECT_DOUBLE_EQ(c.z_walls, 4.0);           // with the walls every disc has four
  EXPECT_EQ(c.np0 + c.np1, 0);
  EXPECT_DOUBLE_EQ(c.z_mech, c.z);
  EXPECT_DOUBLE_EQ(c.z_rr, c.z);
  EXPECT_EQ(c.z_rs + c.z_ss, 0);
  EXPECT_DOUBLE_EQ(m.share.rr, 1.0);
  // Fabric: as many horizontal as vertical normals -> isotropic.
  EXPECT_NEAR(m.fabric.all.phi(0, 0), 0.5, 1e-12);
  EXPECT_NEAR(m.fabric.all.phi(1, 1), 0.5, 1e-12);
  EXPECT_NEAR(m.fabric.all.phi(0, 1), 0.0, 1e-12);
  EXPECT_NEAR(m.fabric.all.deviator, 0.0, 1e-12);
  EXPECT_EQ(m.fabric.strong.count, 0);  // equal forces: none above the mean
  // Every contact carries k_n L delta: the PDF of fn/<fn> is one spike at 1.
  EXPECT_NEAR(m.share.mean, L.force(1e-4), 1e-9 * L.force(1e-4));
  int nonzero = 0;
  for (std::size_t k = 0; k < m.pdf.density.size(); ++k)
    if (m.pdf.density[k] > 0) {
      ++nonzero;
      EXPECT_NEAR(m.pdf.density[k], 1 / m.pdf.bin, 1e-9);
      EXPECT_NEAR(k * m.pdf.bin, 1.0, 1e-9);  // the bin centred on fn/<fn> = 1
    }
  EXPECT_EQ(nonzero, 1);
}

TEST(Micromechanics, SquareLatticeUnderUniaxialLoad) {
  const double dh = 0.5e-4, dv = 2e-4;  // [m] vertical contacts four times as loaded
  SquareLattice L(6, dh, dv);
  const ContactNetwork net = first_step(L.w);
  const Micromechanics m = micromechanics(net);
  const int n = L.n;
  const double fh = L.force(dh), fv = L.force(dv), mean = 0.5 * (fh + fv);
  EXPECT_NEAR(m.share.mean, mean, 1e-9 * mean);
  // Strong (fn > <fn>) = the vertical chains, weak = the horizontal contacts.
  EXPECT_NEAR(m.fabric.strong_fraction, 0.5, 1e-12);
  EXPECT_NEAR(m.fabric.all.deviator, 0.0, 1e-12);
  EXPECT_NEAR(m.fabric.strong.phi(1, 1), 1.0, 1e-12);
  EXPECT_NEAR(m.fabric.strong.deviator, 1.0, 1e-12);
  EXPECT_NEAR(std::abs(m.fabric.strong.angle), std::numbers::pi / 2, 1e-9);
  EXPECT_NEAR(m.fabric.weak.phi(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(m.fabric.weak.angle, 0.0, 1e-9);
  // PDF: two spikes, at fh/<f> = 0.4 and fv/<f> = 1.6, half the contacts each.
  double below = 0, above = 0;
  for (std::size_t k = 0; k < m.pdf.density.size(); ++k) {
    const double x0 = (k - 0.5) * m.pdf.bin, x1 = x0 + m.pdf.bin;
    if (m.pdf.density[k] == 0) continue;
    const bool has_h = x0 <= fh / mean + 1e-9 && x1 >= fh / mean - 1e-9;
    const bool has_v = x0 <= fv / mean + 1e-9 && x1 >= fv / mean - 1e-9;
    EXPECT_TRUE(has_h || has_v) << "density in bin " << k;
    (has_h ? below : above) += m.pdf.density[k] * m.pdf.bin;
  }
  EXPECT_NEAR(below, 0.5, 1e-12);
  EXPECT_NEAR(above, 0.5, 1e-12);
  // Love-Weber over the box, exactly: each column carries fv over n - 1
  // branches of 2r - dv and two wall arms r - dv/2 (the disc-wall point is
  // mid-overlap), likewise each row with fh.
  const double A = L.W * L.H;
  const double syy = n * fv * ((n - 1) * (2 * r - dv) + 2 * (r - dv / 2)) / A;
  const double sxx = n * fh * ((n - 1) * (2 * r - dh) + 2 * (r - dh / 2)) / A;
  EXPECT_NEAR(m.lw_all.sigma(1, 1), syy, 1e-9 * syy);
  EXPECT_NEAR(m.lw_all.sigma(0, 0), sxx, 1e-9 * sxx);
  EXPECT_NEAR(m.lw_all.sigma(0, 1), 0.0, 1e-9 * sxx);
  // The walls: lid n fv / W, sides n fh / H; they differ from Love-Weber only
  // by the half overlap at the wall points (dv / H, 1.4e-3 here).
  EXPECT_NEAR(m.walls.sigma_v, n * fv / L.W, 1e-9 * syy);
  EXPECT_NEAR(m.walls.sigma_h, n * fh / L.H, 1e-9 * sxx);
  EXPECT_NEAR(m.lw_all.sigma(1, 1) / m.walls.sigma_v, 1.0, dv / L.H + 1e-9);
  EXPECT_NEAR(m.lw_all.sigma(0, 0) / m.walls.sigma_h, 1.0, dh / L.W + 1e-9);
  EXPECT_NEAR(m.walls.k0, fh * L.W / (fv * L.H), 1e-9);
}

TEST(Micromechanics, HexagonalLattice) {
  World w = flat_world();
  const int disk = w.add_disk_shape(r);
  const int n = 6;
  const double a = 2 * r - 1e-4;  // [m] lattice pitch, overlap 0.1 mm
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) w.add_body(disk, 0, {i * a + j * a / 2, j * a * std::sqrt(3.0) / 2}, 0);
  const ContactNetwork net = first_step(w);
  const CoordinationStats c = coordination_stats(net);
  // Rhombus patch: n(n-1) bonds along each lattice vector, (n-1)^2 along the third.
  const int bonds = 2 * n * (n - 1) + (n - 1) * (n - 1);
  EXPECT_EQ(c.contacts, bonds);
  EXPECT_DOUBLE_EQ(c.z, 2.0 * bonds / (n * n));
  for (int j = 1; j + 1 < n; ++j)
    for (int i = 1; i + 1 < n; ++i) EXPECT_EQ(c.per_grain[j * n + i], 6) << "interior disc " << i << "," << j;
  // Fabric from the bond count of each direction (0, 60, 120 degrees).
  const Vec2 e1(1, 0), e2(0.5, std::sqrt(3.0) / 2), e3(-0.5, std::sqrt(3.0) / 2);
  const Eigen::Matrix2d phi =
      (n * (n - 1) * (e1 * e1.transpose() + e2 * e2.transpose()) + (n - 1) * (n - 1) * e3 * e3.transpose()) /
      static_cast<double>(bonds);
  const FabricSet f = fabric(net);
  EXPECT_NEAR((f.all.phi - phi).norm(), 0.0, 1e-12);
}

// A 5 x 5 square lattice without walls
// whose centre disc is replaced by a small one touching nobody (a rattler,
// Np0 = 1), plus a disc resting on the left of the middle row (one contact, Np1 = 1).
TEST(Micromechanics, RattlersAreLeftOutOfTheMechanicalCoordination) {
  World w = flat_world();
  const int disk = w.add_disk_shape(r), small = w.add_disk_shape(r / 2);
  const double a = 2 * r - 1e-4;
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 5; ++i) w.add_body(i == 2 && j == 2 ? small : disk, 0, {i * a, j * a}, 0);
  const int lone = w.add_body(disk, 0, {-a, 2 * a}, 0);
  const ContactNetwork net = first_step(w);
  const CoordinationStats c = coordination_stats(net);
  EXPECT_EQ(c.grains, 26);
  EXPECT_EQ(c.contacts, 2 * 5 * 4 - 4 + 1);
  EXPECT_EQ(c.np0, 1);
  EXPECT_EQ(c.per_grain[12], 0);
  EXPECT_EQ(c.np1, 1);
  EXPECT_EQ(c.per_grain[lone], 1);
  EXPECT_DOUBLE_EQ(c.z, 2.0 * 37 / 26);
  EXPECT_DOUBLE_EQ(c.z_mech, (2.0 * 37 - 1) / (26 - 1 - 1));
}

// A table-shaped (non-convex) grain standing on a bar touches it with its two
// feet: one contact of two patches (a multiple contact, seed 004); a block of
// the same width on the bar: one contact, one patch.
ContactNetwork on_a_bar(const geom::Contour& shape, double delta) {
  World w = flat_world();
  const int bar = w.add_polygon_shape("bar", {{-0.04, -0.01}, {0.04, -0.01}, {0.04, 0.01}, {-0.04, 0.01}});
  const int top = w.add_polygon_shape("top", shape);
  const Vec2 c = geom::polygon_props(shape).centroid;  // bodies are placed by their centroid
  w.add_body(bar, 0, {0, 0}, 0);
  w.add_body(top, 0, {c.x(), 0.01 - delta + c.y()}, 0);
  return first_step(w);
}

TEST(Micromechanics, NonConvexGrainTouchingAtTwoPlacesIsOneMultipleContact) {
  const double delta = 1e-4;  // [m] the feet sink this far into the bar
  const ContactNetwork t = on_a_bar({{-0.03, 0}, {-0.02, 0}, {-0.02, 0.02}, {0.02, 0.02}, {0.02, 0}, {0.03, 0},
                                     {0.03, 0.03}, {-0.03, 0.03}}, delta);
  const CoordinationStats s = coordination_stats(t);
  ASSERT_EQ(t.contacts.size(), 1u);
  EXPECT_EQ(s.contacts, 1);
  EXPECT_EQ(s.multiple, 1);
  EXPECT_EQ(s.single, 0);
  EXPECT_EQ(t.contacts[0].patches, 2);
  EXPECT_GE(t.contacts[0].count, 2);
  EXPECT_EQ(s.points, t.contacts[0].count);
  EXPECT_NEAR(t.contacts[0].length, 0.02, 1e-9);  // two feet of 1 cm, flat on the bar
  // Vertical but for the feet's node layouts, which are not exact mirror
  // images (each edge is discretised from its first vertex): tilt ~3e-7.
  EXPECT_NEAR(std::abs(t.contacts[0].normal.y()), 1.0, 1e-6);
  EXPECT_GT(t.contacts[0].fn, 0);
  const ContactNetwork b = on_a_bar({{-0.03, 0}, {0.03, 0}, {0.03, 0.03}, {-0.03, 0.03}}, delta);
  const CoordinationStats sb = coordination_stats(b);
  ASSERT_EQ(b.contacts.size(), 1u);
  EXPECT_EQ(b.contacts[0].patches, 1);
  EXPECT_EQ(sb.single, 1);
  EXPECT_NEAR(b.contacts[0].length, 0.06, 1e-9);
}

// Seed 003 contact-type coordination and seed 000 force share on a
// hand-made network: grains 0, 1 rigid, 2, 3 soft.
TEST(Micromechanics, ContactTypesAndForceShare) {
  ContactNetwork n;
  n.kind = {BodyKind::polygon, BodyKind::disk, BodyKind::soft, BodyKind::soft};
  n.x = n.v = std::vector<Vec2>(4, Vec2(0, 0));
  n.omega = {1.0, -3.0, 0.5, -0.25};
  n.mass = n.area = n.area_now = std::vector<double>(4, 1e-3);
  n.contour_start = {0, 0, 0, 0, 0};
  auto add = [&](int a, int b, ContactType t, double fn) {
    NetContact c;
    c.a = a, c.b = b, c.type = t, c.fn = fn, c.count = 1;
    n.contacts.push_back(c);
  };
  add(0, 1, ContactType::rigid_rigid, 3);
  add(0, 2, ContactType::rigid_soft, 1);
  add(1, 2, ContactType::rigid_soft, 2);
  add(1, 3, ContactType::rigid_soft, 2);
  add(2, 3, ContactType::soft_soft, 4);
  const CoordinationStats c = coordination_stats(n);
  EXPECT_DOUBLE_EQ(c.z_rr, 2.0 * 1 / 2);  // 2 Nc_rr / Np_rigid
  EXPECT_DOUBLE_EQ(c.z_rs, 2.0 * 3 / 4);  // 2 Nc_rs / Np
  EXPECT_DOUBLE_EQ(c.z_ss, 2.0 * 1 / 2);  // 2 Nc_ss / Np_soft
  EXPECT_DOUBLE_EQ(c.z, 2.0 * 5 / 4);
  const ForceShare s = force_share(n);
  EXPECT_DOUBLE_EQ(s.rr, 3.0 / 12);
  EXPECT_DOUBLE_EQ(s.rs, 5.0 / 12);
  EXPECT_DOUBLE_EQ(s.ss, 4.0 / 12);
  const Spin sp = spin(n);
  EXPECT_DOUBLE_EQ(sp.rigid_mean_abs, 2.0);
  EXPECT_DOUBLE_EQ(sp.soft_mean_abs, 0.375);
  EXPECT_DOUBLE_EQ(sp.rigid_max_abs, 3.0);
}

// The snapshot keeps everything the measures need: the network read back
// from an HDF5 snapshot gives the same answers as the live World.
TEST(Micromechanics, SnapshotGivesTheSameNetworkAsTheWorld) {
  SquareLattice L(4, 0.5e-4, 2e-4);
  const ContactNetwork live = first_step(L.w);
  const std::string path = (std::filesystem::temp_directory_path() / "softgrain_micro_roundtrip.h5").string();
  write_snapshot(L.w, path);
  const ContactNetwork back = contact_network(read_snapshot(path), path);
  ASSERT_EQ(back.contacts.size(), live.contacts.size());
  ASSERT_EQ(back.points.size(), live.points.size());
  const Micromechanics a = micromechanics(live), b = micromechanics(back);
  EXPECT_EQ(a.coordination.contacts, b.coordination.contacts);
  EXPECT_EQ(a.coordination.wall_contacts, b.coordination.wall_contacts);
  EXPECT_DOUBLE_EQ(a.coordination.z_mech, b.coordination.z_mech);
  EXPECT_NEAR((a.fabric.strong.phi - b.fabric.strong.phi).norm(), 0.0, 1e-15);
  EXPECT_NEAR((a.lw_all.sigma - b.lw_all.sigma).norm(), 0.0, 1e-12 * a.lw_all.sigma.norm());
  EXPECT_DOUBLE_EQ(a.walls.k0, b.walls.k0);
  EXPECT_EQ(a.pdf.density, b.pdf.density);
}

// Soft-grain shape measures under a prescribed affine deformation: the MLS
// field reproduces a linear field exactly, so the ring is F times the
// reference ring; a regular ring has an isotropic second moment, so the area
// change is det F - 1 and the aspect ratio the ratio of F's principal stretches.
TEST(Micromechanics, SoftGrainAreaChangeAndAspectRatioUnderAffineStretch) {
  World w = flat_world();
  const int s = w.add_soft_shape("rubber", geom::circle_polygon(0.02, 48), mf::SoftMaterial{},
                                 mf::SoftSettings{0.005});
  const Vec2 x0(0.1, 0.2);
  const int body = w.add_soft_body(s, 0, x0, 0);
  w.initialise();
  Eigen::Matrix2d F;
  F << 1.10, 0.0, 0.0, 0.85;  // 10% stretch in x, 15% shortening in y
  for (Vec2& p : w.soft().p) p = x0 + F * (p - x0);
  w.detect_contacts();  // contours from the deformed field
  const ContactNetwork n = contact_network(w);
  const GrainShape g = grain_shape(n, body, contact_length_per_grain(n));
  EXPECT_NEAR(g.area_change, F.determinant() - 1, 1e-9);
  EXPECT_NEAR(g.aspect_ratio, 1.10 / 0.85, 1e-9);
  EXPECT_EQ(g.contact_length, 0);
  const SoftDeformation d = soft_deformation(n);
  EXPECT_EQ(d.count, 1);
  EXPECT_NEAR(d.area_change_mean, F.determinant() - 1, 1e-9);
}

// Contact types from the body kinds in a World: a soft disc pressed 2 mm
// into a rigid bar (rigid-soft) and into a second soft disc (soft-soft).
// The bar contact's length is the chord 2 sqrt(2 r delta) of the penetrating
// arc, less at most one ring spacing at each end.
TEST(Micromechanics, SoftContactTypesAndContactLength) {
  World w = flat_world();
  const double R = 0.02, delta = 0.002;  // [m]
  const int ring = 48;                   // ring spacing 2 pi R / 48 = 2.6 mm
  const int s = w.add_soft_shape("rubber", geom::circle_polygon(R, ring), mf::SoftMaterial{},
                                 mf::SoftSettings{0.005});
  const int bar = w.add_polygon_shape("bar", {{-0.05, -0.01}, {0.05, -0.01}, {0.05, 0.01}, {-0.05, 0.01}});
  w.add_body(bar, 0, {0, 0}, 0);
  const int a = w.add_soft_body(s, 0, {0, 0.01 + R - delta}, 0);
  w.add_soft_body(s, 0, {0, 0.01 + 3 * R - 2 * delta}, 0);
  const ContactNetwork n = first_step(w);
  const CoordinationStats c = coordination_stats(n);
  EXPECT_EQ(c.contacts, 2);
  EXPECT_EQ(c.nc_rs, 1);
  EXPECT_EQ(c.nc_ss, 1);
  EXPECT_DOUBLE_EQ(c.z_rs, 2.0 / 3);
  EXPECT_DOUBLE_EQ(c.z_ss, 2.0 / 2);
  EXPECT_EQ(c.z_rr, 0);
  const double chord = 2 * std::sqrt(2 * R * delta), spacing = 2 * std::numbers::pi * R / ring;
  for (const NetContact& k : n.contacts) {
    EXPECT_EQ(k.patches, 1);
    if (k.type != ContactType::rigid_soft) continue;
    EXPECT_LE(k.length, chord);
    EXPECT_GE(k.length, chord - 2 * spacing);
  }
  EXPECT_GT(contact_length_per_grain(n)[a], 0);
}

// The run columns: one value per name.
TEST(Micromechanics, TimeseriesColumnsMatchTheirHeader) {
  SquareLattice L(3, 1e-4, 1e-4);
  const std::string header = micro_csv_header(), row = micro_csv_row(micromechanics(first_step(L.w)));
  EXPECT_EQ(header.front(), ',');
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), std::count(row.begin(), row.end(), ','));
}

}  // namespace
}  // namespace sg
