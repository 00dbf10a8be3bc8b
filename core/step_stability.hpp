#pragma once
// Linear stability of the time step for the contact network as it stands.
//
// Leapfrog with dashpots on the lagged velocity v_{n-1/2} (contact_law.hpp)
// is stable for M x'' + C x' + K x = 0 when M - dt/2 C - dt^2/4 K is
// positive definite (energy argument; for one degree of freedom it is
// exactly the bound dt <= 2/w (sqrt(1 + zeta^2) - zeta) that
// World::compute_stable_dt uses). The ratio
//
//   lambda = largest eigenvalue of M^(-1/2) (dt/2 C + dt^2/4 K) M^(-1/2)
//
// is therefore <= 1 for a stable step. compute_stable_dt bounds K by a
// body's whole contour in contact, but takes the damping ratio of one pair:
// a grain held by several pairs, each with its own dashpot
// c = 2 zeta sqrt(m_eff K_pair), sees sum_p c_p, which grows with the
// number of pairs. In dense packings lambda can then exceed 1 and a few
// grains oscillate with period 2 dt (docs/design.md, "Stable step").
//
// C and K are assembled from this step's contact points: normal springs
// k_n L stiff and dashpots, tangential springs k_t L and dashpots for
// sticking points (a sliding point has neither). Rigid grains only: pairs
// with a soft (EFG) grain are left out (the soft grains have their own
// stable step, World::soft_stable_dt); walls are fixed.
#include "core/world.hpp"

namespace sg {

struct StepStability {
  double ratio = 0;  // [-] lambda above (power iteration: a lower bound, converged to ~1e-3)
  int body = -1;     // the rigid grain with the largest share of the top eigenvector
};

StepStability step_stability(const World& w, int iterations = 60);

}  // namespace sg
