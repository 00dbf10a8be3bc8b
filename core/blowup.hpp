#pragma once
// Blow-up detection (DESIGN.md section 8): after every step the protocol
// asks whether the state is still physical, and stops with a diagnosis if
// not: what went wrong, which bodies and contact, the step, dt and the
// stiffness/mass pair that bounds dt, and what to change. Kinds:
//   non_finite   NaN/Inf in a position, velocity or soft node
//   penetration  a contact deeper than the bound (the penalty is too soft
//                for the load, or the step too long)
//   energy       energy created without work input: total - initial energy
//                grew beyond a fraction of the energy put in (gravity
//                released + wall work), the signature of an unstable step
//   outside      a grain centre left the container region
//   inverted     a soft grain element with J <= 0 (thrown by the step)
#include "core/world.hpp"

#include <cmath>
#include <string>

namespace sg {

enum class BlowUp { none, non_finite, penetration, energy, outside, inverted };
const char* blow_up_name(BlowUp k);

struct BlowUpLimits {
  double max_depth = INFINITY;   // [m] deepest penetration allowed
  Vec2 lo{-INFINITY, -INFINITY}; // [m] region every body centre must stay in
  Vec2 hi{INFINITY, INFINITY};   // [m]
  double energy_gain = 0.5;      // [-] energy created / energy put in that is a blow-up
  double energy_floor = 0;       // [J/m] allowance on top (round-off while little energy is in)
  double pe_ref = NAN;           // [J/m] potential energy the input is counted from; NaN: no check
};

struct Diagnosis {
  BlowUp kind = BlowUp::none;
  std::string message;  // one line: what, where, when, dt and its limit, what to change
  explicit operator bool() const { return kind != BlowUp::none; }
};

Diagnosis diagnose(const World& w, const BlowUpLimits& lim);
// A step that threw std::domain_error (an inverted soft element).
Diagnosis diagnose_inverted(const World& w, const std::string& what);

}  // namespace sg
