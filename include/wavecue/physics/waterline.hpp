#pragma once
// The submerged part of one cube under a locally flat water surface, and the per-step table
// that all cubes share (forces.hpp explains why one table suffices: every cube has the same
// attitude).
//
// Cube: centre 0, edge a, axes of B. Water "down" direction in B: unit n (= R_WB^T e_z).
// A point r of the cube is under water when  d(r) = h + n . r > 0  (h = depth of the centre).
//
// Per face f (outward normal s e_k, plane r_k = s a/2) the submerged polygon is the square
// clipped by d > 0 (Sutherland-Hodgman on 4 corners): area A_f, centroid g_f.
// Volume and first moment follow from the divergence theorem with the origin r0 = -h n on the
// water plane, where the cap (the waterplane polygon) contributes nothing because
// (r - r0) . n_cap = 0 there:
//   V         = 1/3 sum_f A_f c_f,                c_f = (r - r0) . (s e_k) = a/2 - s r0_k
//   int r dV  = 1/4 sum_f c_f A_f (g_f - r0) + r0 V
// (from div((r-r0)_j (r-r0)) = 4 (r-r0)_j). Exact; checked against wavecue_hull's
// cube_clip in tests/physics/model.
//
// Table: h in [-h_max, h_max], h_max = a/2 (|n_x|+|n_y|+|n_z|), K equal intervals, exact at the
// samples, linear in between; the symmetry V(-h) = a^3 - V(h), A_f(-h) = a^2 - A_opp(f)(h),
// S(-h) = S(h) (point reflection of the dry part) halves the work. Outside the range: dry (0) or fully wet (a^3, a^2, S = 0).

#include <array>

#include <Eigen/Core>

namespace wavecue::physics {

struct CubeWet {
  double volume = 0.0;                       // submerged volume, m^3
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  // int r dV about the cube centre, m^4
  std::array<double, 6> area{};              // submerged area per face (+x,-x,+y,-y,+z,-z), m^2
};

/// Exact clipping of one cube (edge a) by the plane h + n . r = 0. n must be unit.
CubeWet cube_wet(double a, const Eigen::Vector3d& n, double h) noexcept;

class WaterlineTable {
 public:
  static constexpr int kMaxIntervals = 64;
  /// K in [2, kMaxIntervals], even. noexcept, no allocation.
  void build(double a, const Eigen::Vector3d& n, int K) noexcept;

  /// Interpolated values at depth h. Columns: 0 volume, 1..3 moment, 4..9 face areas.
  static constexpr int kCols = 10;
  void lookup(double h, double* out) const noexcept {
    double s = (h + h_max_) * inv_dh_;
    s = s > 0.0 ? (s < k_ ? s : k_) : 0.0;  // NaN -> 0 (no UB); the caller checks h
    int j = static_cast<int>(s);
    if (j >= K_) j = K_ - 1;
    const double t = s - j;
    const double* r0 = rows_[j].data();
    const double* r1 = rows_[j + 1].data();
    for (int c = 0; c < kCols; ++c) out[c] = r0[c] + t * (r1[c] - r0[c]);
  }
  double h_max() const noexcept { return h_max_; }
  int intervals() const noexcept { return K_; }
  const std::array<double, kCols>& row(int j) const noexcept { return rows_[j]; }
  /// Raw access for batched kernels (boat_model.cpp): rows are contiguous, stride kCols;
  /// row j covers h = -h_max + j / inv_dh. lookup() is the reference of the arithmetic.
  const double* data() const noexcept { return rows_[0].data(); }
  double inv_dh() const noexcept { return inv_dh_; }

 private:
  std::array<std::array<double, kCols>, kMaxIntervals + 1> rows_{};
  static_assert(sizeof(std::array<std::array<double, kCols>, 2>) == 2 * kCols * sizeof(double),
                "rows must be contiguous for data()");
  double h_max_ = 0.0, inv_dh_ = 0.0, k_ = 0.0;
  int K_ = 2;
};

}  // namespace wavecue::physics
