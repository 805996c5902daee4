#pragma once
// Synthetic boat manoeuvres as MotionCue sequences, for testing, tuning and evaluating the
// washout before (and besides) the physics model. Each is built from a kinematic description
// of the boat -- heading psi(t), horizontal speed V(t), heave z(t) (NED, down), roll phi(t),
// pitch theta(t), all smooth -- and is therefore consistent:
//     a_W = (dV/dt cos psi - V dpsi/dt sin psi,  dV/dt sin psi + V dpsi/dt cos psi,  d2z/dt2)
//     f_H = R_WH^T (a_W - g_W),   R_WH = Rz(psi) Ry(theta) Rx(phi),   g_W = (0, 0, +g)
//     w_H = T^-1(phi, theta) (dphi/dt, dtheta/dt, dpsi/dt)
// (H is taken at the boat's reference point: lever-arm terms are left out.)
//
// Names: "rest", "surge_step", "acceleration", "braking", "turn", "waves"
// (docs/cueing.md describes each).

#include <string>
#include <string_view>
#include <vector>

#include "wavecue/core/types.hpp"
#include "wavecue/core/conventions.hpp"

namespace wavecue::cueing {

struct Manoeuvre {
  std::string name;
  std::string description;
  double sample_period_s = 0.001;
  std::vector<MotionCue> cues;
};

/// All manoeuvre names, in the order of the docs table.
std::vector<std::string> manoeuvre_names();
/// Throws std::invalid_argument for an unknown name.
Manoeuvre make_manoeuvre(std::string_view name, double sample_period_s = 0.001);

}  // namespace wavecue::cueing
