#pragma once
// Micromechanics of one state (issue 6, docs/micromechanics.md): coordination
// and contact types, force share, fabric, normal-force PDF, Love-Weber stress
// and K0, grain spin, soft-grain deformation. Every measure works on a
// ContactNetwork (core/contact_network.hpp: what "a contact" is), so runs
// (timeseries.csv columns) and `softgrain analyze` share one definition.
// Stresses are compression-positive, as the wall stresses of the protocols.
#include "core/contact_network.hpp"

#include <Eigen/Core>

#include <vector>

namespace sg {

// Coordination. Nc counts grain-grain contacts; c_i is grain i's count.
//   z      = 2 Nc / Np
//   z_mech = (2 Nc - Np1) / (Np - Np0 - Np1)   (seed 002 eq. 8: grains with 0
//            or 1 contact carry no stress; 0 when every grain is such a rattler)
//   z_walls = (2 Nc + N_wall) / Np              (wall contacts counted once)
//   seed 003, with its sand = our rigid and its rubber = our soft:
//   z_rr = 2 Nc_rr / Np_rigid,  z_rs = 2 Nc_rs / Np,  z_ss = 2 Nc_ss / Np_soft
struct CoordinationStats {
  int grains = 0, rigid = 0, soft = 0;
  int contacts = 0, wall_contacts = 0, points = 0;
  int single = 0, multiple = 0;           // grain-grain contacts with one / several patches
  int np0 = 0, np1 = 0;                   // grains with 0 and 1 grain-grain contacts
  int nc_rr = 0, nc_rs = 0, nc_ss = 0;
  double z = 0, z_mech = 0, z_walls = 0, z_rr = 0, z_rs = 0, z_ss = 0;
  std::vector<int> per_grain;             // c_i
};
CoordinationStats coordination_stats(const ContactNetwork& n);

// Share of the summed grain-grain normal force sum(max(fn, 0)) carried by each
// contact type (seed 000 fig. 9); 0 when no contact carries force.
struct ForceShare {
  double total = 0;                       // [N/m]
  double mean = 0;                        // [N/m] <fn> over grain-grain contacts
  double rr = 0, rs = 0, ss = 0;          // [-], sum to 1
};
ForceShare force_share(const ContactNetwork& n);

// Fabric of contact normals (seed 002 eqs. 13-14 in 2D):
//   phi = 1/N sum n (x) n, principal values phi1 >= phi2 (phi1 + phi2 = 1),
//   deviator = phi1 - phi2: the 2D counterpart of eq. 14 (the 3D
//   von-Mises-type norm of the principal differences); 0 isotropic, 1 all
//   normals parallel; half the Rothenburg-Bathurst anisotropy a = 2 (phi1 - phi2);
//   angle: of the major direction, in (-pi/2, pi/2] [rad].
// Strong contacts: fn > <fn> (seed 002, Radjai), weak the others; "greater"
// with a relative margin of 1e-9, so that equal forces (which differ from
// their mean by round-off) are all weak.
struct Fabric {
  int count = 0;
  Eigen::Matrix2d phi = Eigen::Matrix2d::Zero();
  double phi1 = 0, phi2 = 0, deviator = 0, angle = 0;
};
struct FabricSet {
  Fabric all, strong, weak;
  double strong_fraction = 0;             // [-] of the grain-grain contacts
};
FabricSet fabric(const ContactNetwork& n);
bool strong_contact(double fn, double mean);
// The grain-grain contact normals: all, strong and weak.
void contact_normals(const ContactNetwork& n, std::vector<Vec2>& all, std::vector<Vec2>& strong,
                     std::vector<Vec2>& weak);
Fabric fabric_of(const std::vector<Vec2>& normals);

// Normalised normal-force PDF (seed 002 fig. 11): density of fn / <fn> over
// the grain-grain contacts, bins centred on k w: [(k - 1/2) w, (k + 1/2) w),
// bin 0 = [0, w/2); integral 1.
struct ForcePdf {
  double bin = 0.1;                       // [-] width in fn / <fn>
  std::vector<double> density;            // [-]
  double max_ratio = 0;                   // largest fn / <fn>
};
ForcePdf force_pdf(const ContactNetwork& n, double bin = 0.1);

// Love-Weber stress: the stress moment of each grain,
//   M_i = sum over its contact points c of F_c,i (x) (x_c - x_i),
// F_c,i the point force on grain i (grain-grain and grain-wall points),
// and sigma = -(1/A) sum_i M_i over the grains whose centre lies in the
// window [lo, hi] of area A (symmetrised). For the whole container it equals
// the wall stresses of a static packing without gravity (virial theorem).
struct Stress {
  Eigen::Matrix2d sigma = Eigen::Matrix2d::Zero();  // [Pa] compression positive
  Vec2 lo{0, 0}, hi{0, 0};                          // [m] window
  int grains = 0;
  double k0() const { return sigma(1, 1) != 0 ? sigma(0, 0) / sigma(1, 1) : 0; }
};
Stress love_weber(const ContactNetwork& n, Vec2 lo, Vec2 hi);

// The container: side walls (normal +-x), base (normal +y), lid or piston
// (normal -y, optional). Without a lid the top is the highest contour node.
struct Container {
  bool found = false, lid = false;
  int left = -1, right = -1, base = -1, top = -1;
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;  // [m]
};
Container container(const ContactNetwork& n);

// Wall stresses as the oedometer records them: sigma_v = lid force / width
// (no lid: base force / width), sigma_h = mean side-wall force / height.
struct WallStress {
  double sigma_v = 0, sigma_h = 0, k0 = 0;  // [Pa], [Pa], [-]
};
WallStress wall_stress(const ContactNetwork& n, const Container& c);

// Central window: the container shrunk by `margin` [m] on every side.
void central_window(const Container& c, double margin, Vec2& lo, Vec2& hi);

// Grain spin (seed 000 fig. 10) [rad/s]: rigid grains' angular velocity and
// soft grains' mean rotation rate (L / I of their nodes).
struct Spin {
  int rigid = 0, soft = 0;
  double rigid_mean_abs = 0, rigid_rms = 0, rigid_max_abs = 0;
  double soft_mean_abs = 0, soft_rms = 0, soft_max_abs = 0;
};
Spin spin(const ContactNetwork& n);

// Soft-grain deformation: area change A_now / A_ref - 1, contact length
// (sum over the grain's contacts, walls included) [m], aspect ratio of the
// current ring = sqrt(I_max / I_min) of its second moment of area (1 for a
// circle; the equivalent ellipse's axis ratio).
struct GrainShape {
  double area_change = 0, contact_length = 0, aspect_ratio = 1;
};
GrainShape grain_shape(const ContactNetwork& n, int i, const std::vector<double>& contact_length);
std::vector<double> contact_length_per_grain(const ContactNetwork& n);
struct SoftDeformation {
  int count = 0;
  double area_change_mean = 0, area_change_min = 0;  // [-] (negative: compressed)
  double contact_length_mean = 0;                     // [m]
  double aspect_ratio_mean = 0, aspect_ratio_max = 0; // [-]
};
SoftDeformation soft_deformation(const ContactNetwork& n);

// Median equivalent diameter sqrt(4 A / pi) of the grains [m].
double median_diameter(const ContactNetwork& n);

// All of it, for timeseries rows and `softgrain analyze`.
struct Micromechanics {
  CoordinationStats coordination;
  ForceShare share;
  FabricSet fabric;
  ForcePdf pdf;
  Container box;
  WallStress walls;
  Stress lw_all, lw_window;     // whole container; central window (one d in from every side)
  Spin spin;
  SoftDeformation soft;
  double d50 = 0;               // [m]
};
Micromechanics micromechanics(const ContactNetwork& n, double pdf_bin = 0.1);

// timeseries.csv: the columns appended by the run loops (same order as the row).
std::string micro_csv_header();  // starts with ','
std::string micro_csv_row(const Micromechanics& m);
std::string micro_csv_blank();  // the same columns, NaN

}  // namespace sg
