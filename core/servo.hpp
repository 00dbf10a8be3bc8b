#pragma once
// Stress control of a wall (DESIGN.md section 3, stage `control`): a wall
// in servo moves along its normal (v > 0 towards the grains) with
//
//   v = v_hold + g e + (K dt / (K dt + C)) v_I,   g = alpha L / (K dt + C),
//   e = sigma_target - sigma,  sigma = normal force of the grains / L,
//   |v - u| <= v_max,
//
// K [Pa = N/m per m] the summed normal stiffness of the wall's contact
// points this step (k_n x effective length of each), C [Pa s] the summed
// dashpot coefficients of those contacts (2 zeta sqrt(m K_grain) per grain,
// m the grain's mass: an upper bound for soft grains), u [m/s] the normal
// speed of the grains at the contact points (stiffness-weighted) relative to
// the sample's centre of mass, and v_hold the wall speed that leaves the next
// step's force unchanged.
//
// Why: between two steps the wall force changes through the springs and
// the dashpots of its contacts i, with w_i = v - u_i the approach speed of
// the wall to grain i (u_i after this step's integration, the speed the
// grain moves with while the wall moves):
//   F_{n+1} - F_n = sum_i k_i dt w_i + c_i (w_i - w_i,prev).
// v_hold solves this for a zero change: v_hold = (K dt u + sum_i c_i (u_i +
// w_i,prev)) / (K dt + C): the wall follows its grains and keeps its dashpot
// force. The proportional part g e then changes the force by exactly
// alpha L e: the error shrinks by (1 - alpha) per step, stable for
// 0 < alpha < 2 whatever C / (K dt) is (~5-12 here) and however the grains
// move (they are followed, not assumed still). An ideal constant-pressure
// boundary (a membrane) is the alpha = 1 limit: its speed is whatever the
// grains' is. Without following the grains (u = 0, the earlier law
// v = g e + v_I) a wall moves only as fast as its error drives it: the grains
// at the side walls of the biaxial shear move at 5 mm/s (median) to 37 mm/s
// (1% of the steps; 0.1 m/s at most when a force chain buckles), which takes
// e = u / g = 9% (median) to 65% of the confining stress, and the side stress
// stayed 5-40% low for 2.5-10 inertial times (docs/biaxial.md "Holding a
// stress"); a higher cap did not help (it did not bind).
// Why relative to the centre of mass: a stress on every side fixes the
// sample's shape, not its place; walls that followed every grain motion would
// leave the sample's translation free (seen: released from gravity in a
// consolidation, the base pushed the packing and the walls, drifting with it,
// reached 0.6 m/s). The walls follow the sample's deformation, and its drift
// is resisted by g e as by a wall anchored to the frame (a fixed base in a
// laboratory). The servo acts on the grains like the constant target force
// behind a Maxwell element of time ~dt / alpha, adding no resonance of its own.
//
// The cap bounds the approach speed relative to the grains, |v - u| <= v_max:
// the speed of impact on a grain (its overlap and kinetic energy), and,
// without contact (K = 0: v = +-v_max, nothing to follow), the speed of a
// consolidation from a loose start. A wall in contact moving with its grains
// is not an impact, so the absolute speed is not capped.
//
// Integral part (PI): v_I += (alpha / N) alpha L e / (K dt) each step
// changes the force by K dt v_I per step (e_{n+1} = (1 - alpha) e_n - J_n,
// J_{n+1} = J_n + (alpha^2 / N) e_n with J = K dt v_I / L: by Jury's test
// the roots lie inside the unit circle for N > alpha). It removes the steady
// error that following leaves: the sample's drift, not followed, and the
// packing behind the contacts, softer than K (without it the biaxial side
// walls' windowed error was 1.1% at mu = 0). v_I is clamped to the cap, frozen
// without contacts and while the cap binds (no wind-up during an approach).
// N = integral_ratio.
#include "core/world.hpp"

namespace sg {

// What the force on a wall responds to this step: contact stiffness K [Pa]
// (N/m per m of travel, per m of thickness), dashpot coefficient C [Pa s],
// the grains' normal speed u [m/s] at the contact points (stiffness-weighted,
// relative to the sample's centre of mass, > 0 away from the wall) and the
// wall speed v_hold [m/s] that leaves the next step's force unchanged (both 0
// for a grain held still by a wall at rest).
struct WallResponse {
  double k = 0, c = 0, u = 0, hold = 0;
};

// The law's settings.
struct ServoGains {
  double relaxation = 0.5;     // [-] alpha, (0, 2)
  double max_speed = 0.01;     // [m/s] v_max on |v - u|
  double integral_ratio = 10;  // [-] N; 0: proportional only
};

// Speed of a servo wall along its normal [m/s], > 0 towards the grains.
//   sigma, target [Pa]; length L [m]; dt [s]; v_integral [m/s]: the integral
//   part, updated.
double servo_speed(double sigma, double target, double length, const WallResponse& r, double dt,
                   const ServoGains& g, double& v_integral);

// Normal stress of the grains on wall w [Pa]: the force component against
// its normal, spread over the servo length (w.servo.length).
double wall_normal_stress(const Wall& w);

// Per wall, this step (after the integrate stage): K = sum over its contact
// points of k_n x effective length; C = sum over its grains of
// 2 zeta sqrt(m K_grain); u and v_hold as above (a soft grain's speed at its
// contact points is that of this step's contact, v_{n-1/2}, one step old).
std::vector<WallResponse> wall_response(const World& w);

// The control stage's servo update: sets the velocity of every wall whose
// servo is active from this step's wall force (World::control calls it
// before it moves the walls).
void apply_servos(World& w);

}  // namespace sg
