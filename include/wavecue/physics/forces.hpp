#pragma once
// Per-cube forces of the paper (Casas et al. 2012, eqs. 1-6, 15) on a hull of N equal cubes.
//
// Cube i: centre c_i (B, relative to the CoM), edge a, mass m_i, exposed-face mask (faces
// hidden by a neighbour were removed at load time by wavecue_hull), inflation s_i in [0,1]
// (scales its buoyancy: a punctured tube). Face f has outward normal
// n_f in {+-x, +-y, +-z} of B. All cubes share R_WB, so the submerged part of every cube
// depends only on the depth h_i of its centre below the local water surface and on the water's
// "down" direction in B, n_B = R_WB^T e_z:
//   h_i = z_W(c_i) + eta(x_i, y_i, t)                (NED: the surface is at z = -eta)
//   V(h), first moment S(h) = V * (centroid offset), submerged face areas A_f(h)
// are tabulated once per step over h in [-h_max, h_max], h_max = a/2 (|n_x|+|n_y|+|n_z|),
// from exact plane-cube clipping (the water surface is taken locally flat and horizontal at
// the height eta over one cube), then read per cube by linear interpolation.
//
//   weight        F = m_i g                         (1)   (sum: m g at the CoM, no moment)
//   buoyancy      F = -rho_w g s_i V_i e_z at c_i + S_i/V_i       (2)
//   air drag      u = wind - v_i  (wind = 0 on faces shadowed by an obstacle)   (3)
//                 F_f = 1/2 rho_a C_a,k A_f^air (u . n_f)^2 (-n_f)  if u . n_f < 0   (4)
//   water drag    u = swell + v_sea - v_i                                         (5)
//                 F_f = 1/2 rho_w C_w,k A_f^sub |u.n_f| (|u.n_f| + v0) (-n_f)  if u . n_f < 0  (6)
//                 (v0 = 0 is the paper; v0 > 0 adds a linear part that stands for wave-radiation
//                 damping, which a quadratic drag lacks at small speeds: the boat settles)
//   planing lift  (addition, docs/physics.md "Planing") on each submerged bottom face (+z_B),
//                 read as the piece of the V bottom it stands for: a panel of deadrise b with
//                 normal n = (0, s sin b, cos b), s = +1 starboard / -1 port of the CoM:
//                 w = -u . n + sin(tau0) |u_t|              (inflow through the panel)
//                 L = 1/2 rho_w C_L A_+z^sub |u_t| w_+,     F = -n L       (7)
//                 u_t = (u_x, u_y). Running straight, w = V sin(trim) cos b: lift ~ trim, and
//                 the side components (+-sin b) cancel. In a turn the stern slides out (u_y
//                 into the outer side): the outer half of the V meets more flow and its panel
//                 force pushes the hull towards the centre of the turn. (Its roll moment is
//                 small: a panel's normal near the keel passes close to the CoM; the bank into
//                 the turn comes from the propeller's side force, applied low.) tau0: a
//                 built-in angle of attack (0 here).
//   step lift     the lattice turns a bottom that rises forward (forefoot, bow) into steps: a
//                 wetted front face (+x) of a cube whose bottom face (+z) is also exposed stands
//                 for the slope tan(alpha) = A_+x / A_+z of that surface, whose inflow adds
//                 -u_x tan(alpha) to w. Summed over a step, its lift is
//                 L_s = 1/2 rho_w C_L k_s A_+x^sub |u_t| (-u_x)_+   (-z_B)        (8)
//                 (k_s = planing_step_lift). The sum of A_+x over a slope is tan(alpha) times
//                 its plan area for any cube size. It acts at the bow, ahead of the CoM: this
//                 is what raises the bow on the way over the hump; once planing, the bow is
//                 out of the water and it fades, so the trim falls with speed.
//   friction      skin friction on each submerged bottom face, along the flow past it:
//                 F = 1/2 rho_w C_f A_+z^sub |u_t| (u_x, u_y, 0) at the face centre   (9)
//                 (the paper's drag is normal to faces only; a planing hull's drag is mostly
//                 friction and induced drag, L tan(trim), which (7) gives by acting along -n).
//   propeller     engine.hpp (14), at the helix cube, times its submerged fraction.
// A_f^air = exposed(f) (a^2 - A_f^sub). k = axis of f. The drag of eqs. 4 and 6 is taken on
// the face-normal component of the apparent velocity: a face is a flat plate that resists
// flow through it; for a cube moving along an axis this is exactly the paper's
// 1/2 rho C A v|v|, and it makes an inclined bottom produce the pressure (lift) it should.
// Face forces act along n_f, so applying them at the face centre or the cube centre gives the
// same moment; v_i is the velocity of the cube centre.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "wavecue/physics/hull.hpp"

namespace wavecue::physics {

// The hull (cube centres, masses, exposed faces, inflation, helix cube, point masses) is
// wavecue_hull's HullCubes (hull.hpp); faces are indexed +x,-x,+y,-y,+z,-z as there.

struct ForceParams {
  double water_density_kg_m3 = 1025.0;
  double air_density_kg_m3 = 1.225;
  double gravity_m_s2 = 9.80665;
  std::array<double, 3> air_drag{8.0, 1.0, 6.0};    // C per face axis x, y, z (Table 2)
  std::array<double, 3> water_drag{0.5, 7.0, 1.0};  // C per face axis x, y, z (Table 2)
  double planing_lift = 0.0;        // C_L of the planing-lift addition (0 = paper only)
  double water_linear_speed_m_s = 0.0;  // v0: water drag ~ u(|u| + v0) (linear damping)
  double planing_angle_rad = 0.0;   // built-in angle of attack of the bottom (rocker, V)
  double planing_deadrise_rad = 0.0;  // b of (7): the V the bottom faces stand for (0: flat)
  double planing_step_lift = 0.0;   // k_s of (8): lift of the front faces of bottom steps
  double bottom_friction = 0.0;     // C_f of (9): skin friction of the wetted bottom (0: none)
  int table_intervals = 16;         // per-step V(h), S(h), A_f(h) table resolution
  double shadow_range_m = 50.0;     // rays for wind shadow reach this far
};

/// A force (in B) and its moment about the CoM (in B).
struct Wrench {
  Eigen::Vector3d F_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d M_B = Eigen::Vector3d::Zero();
  void clear() noexcept { F_B.setZero(); M_B.setZero(); }
};

/// Per-kind breakdown for plots and tests.
struct ForceBreakdown {
  Wrench weight, buoyancy, air, water, lift, propeller;
  Wrench total;
  double submerged_volume_m3 = 0.0;
  double helix_submerged = 0.0;     // fraction of the helix cube under water
  int shadowed_faces = 0;           // faces with wind zeroed by an obstacle
  int sea_patch_outside = 0;        // cubes (or columns, with SeaLattice) outside the grid, clamped to its edge; 0 when direct
  bool sea_from_patch = false;      // this evaluation took the sea from a grid (SeaLattice or SeaPatch)
};

/// What the integrator carries: CoM-based rigid state plus the engine speed.
struct RigidState {
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();             // CoM in W
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();   // attitude
  Eigen::Vector3d v_WC_W = Eigen::Vector3d::Zero();           // CoM velocity in W
  Eigen::Vector3d w_WB_B = Eigen::Vector3d::Zero();           // angular velocity in B
  double engine_rad_s = 0.0;
};

/// Output of one force evaluation.
struct ForceResult {
  ForceBreakdown breakdown;
  Eigen::Vector3d F_W = Eigen::Vector3d::Zero();   // total force (incl. weight) in W
  Eigen::Vector3d M_B = Eigen::Vector3d::Zero();   // total moment about the CoM in B
  double engine_accel_rad_s2 = 0.0;
};

class ForceWorkspace;  // SoA scratch of the force loop (src/physics/model)

}  // namespace wavecue::physics
