#pragma once
// One cube of the hull against a locally planar water surface: submerged volume, centroid of
// the submerged part, wetted area of each face (paper, section 2: buoyancy at the centroid of
// the submerged part; air drag on the exposed area = face area - wetted area; water drag on
// the wetted area).
//
// GEOMETRY. Cube of edge h, centred at the origin of its own axes, which are B's axes (every
//   cube of the hull is aligned with B). The water is the half-space
//       phi(u) = depth_m + n_B . u > 0          (u: point relative to the cube centre, in B)
//   with n_B the UNIT normal of the surface pointing DOWN into the water, expressed in B, and
//   depth_m the depth of the cube centre below the surface plane, measured along n_B.
//   water_plane_at_cube() makes (n_B, depth_m) from the sea's height and slope at the cube:
//   the surface z_W = -eta(x,y) linearised at the cube's (x_c, y_c):
//       phi_W(p) = p.z + eta + deta_dx (p.x - x_c) + deta_dy (p.y - y_c)    (vertical depth)
//       n_W = (deta_dx, deta_dy, 1) / sqrt(1 + deta_dx^2 + deta_dy^2),  n_B = R_WB^T n_W,
//       depth_m = (p_Wc.z + eta) / sqrt(1 + deta_dx^2 + deta_dy^2).
//
// FAST (clip_cube, the per-cube per-step path; noexcept, no allocation, no loops beyond the
//   8 vertices / 4 face corners):
//   * fully dry (depth <= -r) or fully wet (depth >= r), r = h/2 (|n1|+|n2|+|n3|): early exit.
//   * otherwise the closed form by inclusion-exclusion over the 8 vertices: reflect the axes so
//     that every m_i = |n_i| >= 0 and measure t from the driest corner (t = u + h/2 after the
//     reflection); the DRY part is {t in [0,h]^3 : m.t < c}, c = h/2 (m1+m2+m3) - depth (the wet
//     part is the same form seen from the wettest corner, c' = h/2 sum m + depth; the smaller of
//     the two is computed directly, the other as h^3 minus it). With v the corners in {0,h}^3
//     and d_v = c - m.v:
//         V      = sum_v (-1)^|v| max(0, d_v)^3 / (6 m1 m2 m3)
//         M_i    = sum_v (-1)^|v| [ v_i max(0,d_v)^3 / (6 m1 m2 m3) + max(0,d_v)^4 / (24 m1 m2 m3 m_i) ]
//         centroid_i = M_i / V (then shifted back to the cube centre and un-reflected).
//     The wetted area of a face is computed exactly for any normal: the integral over one face
//     axis of the clamped linear wet length along the other (no division by a small component).
//   * the formulas divide by the normal's components. A component |n_i| < kClipEpsilon (1e-3)
//     is treated as exactly zero: the region is a prism along axis i, evaluated with the plane
//     at the axis' mid-point (volume = h * the 2-D area, centroid_i = 0; the 2-D/1-D formulas
//     are the same inclusion-exclusion with max(0,d)^2/2 or max(0,d)). A level cube
//     (n = (0,0,+-1)) is therefore exact and unbiased (no spurious roll/pitch moment).
//   ERROR (tests/physics/hull/cube_clip_test.cpp, 200,000 random planes and orientations, a third
//     of them within 1e-1 .. 1e-9 of an axis): all |n_i| >= 1e-3: |dV| < 1e-9 h^3, |d(V c)| <
//     1e-8 h^4 (rounding only). Some |n_i| < 1e-3: |dV| < 2e-4 h^3 and |d(V c)| < 2e-4 h^4
//     (bound ~ eps/8). Face areas: < 1e-9 h^2 for every normal.
// EXACT (clip_cube_exact, reference for tests): clips the 6 face polygons by the plane, closes
//   the cut with the section polygon and integrates volume and first moments over the closed
//   polyhedron (divergence theorem); face areas by clipping each face polygon (shoelace).

#include <array>
#include <cstddef>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "wavecue/physics/hull.hpp"

namespace wavecue::physics {

inline constexpr double kClipEpsilon = 1e-3;

struct CubeClip {
  double volume_m3 = 0.0;                          // submerged volume, 0 .. h^3
  Eigen::Vector3d centroid_B_m = Eigen::Vector3d::Zero();  // of the submerged part, relative to the cube centre, B axes (0 when dry)
  std::array<double, kFaces> wetted_area_m2{};     // per face (Face order), 0 .. h^2
};

struct CubeWaterPlane {
  Eigen::Vector3d n_B = Eigen::Vector3d(0, 0, 1);  // unit, pointing down into the water, B axes
  double depth_m = 0.0;                            // of the cube centre, along n (> 0 submerged)
};

/// The local water plane at a cube (see the header comment). R_WB: attitude of B; p_Wc: cube
/// centre in W; eta, slopes: the sea at (p_Wc.x, p_Wc.y).
inline CubeWaterPlane water_plane_at_cube(const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& p_Wc,
                                          double eta_m, double deta_dx, double deta_dy) noexcept {
  const Eigen::Vector3d g(deta_dx, deta_dy, 1.0);
  const double inv = 1.0 / g.norm();
  return {R_WB.transpose() * (g * inv), (p_Wc.z() + eta_m) * inv};
}

/// Fast closed form (the per-step path). n_B must be unit length (|n| error of 1e-9 is fine).
CubeClip clip_cube(double h, const Eigen::Vector3d& n_B, double depth_m) noexcept;
/// Only the submerged volume and centroid (skips the faces).
double clip_cube_volume(double h, const Eigen::Vector3d& n_B, double depth_m,
                        Eigen::Vector3d* centroid_B_m) noexcept;

/// Exact polyhedral reference (slow; tests and the image generator). Allocation-free as well.
CubeClip clip_cube_exact(double h, const Eigen::Vector3d& n_B, double depth_m) noexcept;

}  // namespace wavecue::physics
