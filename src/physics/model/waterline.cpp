#include "wavecue/physics/waterline.hpp"

#include <cmath>

namespace wavecue::physics {
namespace {

// Face f: axis k, sign s; in-plane axes u, v. Corners of the square in 3-D (centre-relative).
struct FaceGeom {
  int k, u, v;
  double s;
};
constexpr FaceGeom kGeom[6] = {{0, 1, 2, 1.0},  {0, 1, 2, -1.0}, {1, 2, 0, 1.0},
                               {1, 2, 0, -1.0}, {2, 0, 1, 1.0},  {2, 0, 1, -1.0}};

// Clip a square face by d = h + n.r > 0; returns area and 3-D centroid.
void clip_face(int f, double a, const Eigen::Vector3d& n, double h, double& area,
               Eigen::Vector3d& centroid) noexcept {
  const FaceGeom& g = kGeom[f];
  const double half = 0.5 * a;
  // Square corners in (u, v), counter-clockwise.
  const double cu[4] = {-half, half, half, -half};
  const double cv[4] = {-half, -half, half, half};
  const double d0 = h + n[g.k] * g.s * half;  // depth at the face centre
  double d[4];
  for (int i = 0; i < 4; ++i) d[i] = d0 + n[g.u] * cu[i] + n[g.v] * cv[i];
  // Sutherland-Hodgman against d > 0: at most 5 vertices.
  double pu[8], pv[8];
  int m = 0;
  for (int i = 0; i < 4; ++i) {
    const int j = (i + 1) & 3;
    const bool in_i = d[i] > 0.0, in_j = d[j] > 0.0;
    if (in_i) { pu[m] = cu[i]; pv[m] = cv[i]; ++m; }
    if (in_i != in_j) {
      const double t = d[i] / (d[i] - d[j]);
      pu[m] = cu[i] + t * (cu[j] - cu[i]);
      pv[m] = cv[i] + t * (cv[j] - cv[i]);
      ++m;
    }
  }
  area = 0.0;
  centroid.setZero();
  if (m < 3) return;
  double A2 = 0.0, gu = 0.0, gv = 0.0;
  for (int i = 0; i < m; ++i) {
    const int j = (i + 1) % m;
    const double cr = pu[i] * pv[j] - pu[j] * pv[i];
    A2 += cr;
    gu += (pu[i] + pu[j]) * cr;
    gv += (pv[i] + pv[j]) * cr;
  }
  if (A2 <= 1e-300) return;
  area = 0.5 * A2;
  centroid[g.k] = g.s * half;
  centroid[g.u] = gu / (3.0 * A2);
  centroid[g.v] = gv / (3.0 * A2);
}

}  // namespace

CubeWet cube_wet(double a, const Eigen::Vector3d& n, double h) noexcept {
  CubeWet w;
  const Eigen::Vector3d r0 = -h * n;
  const double half = 0.5 * a;
  double V = 0.0;
  Eigen::Vector3d M = Eigen::Vector3d::Zero();
  for (int f = 0; f < 6; ++f) {
    double A;
    Eigen::Vector3d g;
    clip_face(f, a, n, h, A, g);
    w.area[f] = A;
    if (A <= 0.0) continue;
    const double c = half - kGeom[f].s * r0[kGeom[f].k];
    V += A * c;
    M += c * A * (g - r0);
  }
  w.volume = V / 3.0;
  w.moment = 0.25 * M + r0 * w.volume;
  return w;
}

void WaterlineTable::build(double a, const Eigen::Vector3d& n, int K) noexcept {
  if (K < 2) K = 2;
  if (K > kMaxIntervals) K = kMaxIntervals;
  if (K % 2) ++K;
  if (K > kMaxIntervals) K = kMaxIntervals;
  K_ = K;
  k_ = K;
  h_max_ = 0.5 * a * (std::fabs(n.x()) + std::fabs(n.y()) + std::fabs(n.z()));
  if (h_max_ < 1e-12) h_max_ = 1e-12;
  const double dh = 2.0 * h_max_ / K;
  inv_dh_ = 1.0 / dh;
  const double a2 = a * a, a3 = a2 * a;
  for (int j = 0; j <= K / 2; ++j) {
    const double h = -h_max_ + j * dh;
    CubeWet w = (j == 0) ? CubeWet{} : cube_wet(a, n, h);
    auto& r = rows_[j];
    auto& q = rows_[K - j];
    r[0] = w.volume;
    r[1] = w.moment.x(); r[2] = w.moment.y(); r[3] = w.moment.z();
    for (int f = 0; f < 6; ++f) r[4 + f] = w.area[f];
    if (K - j != j) {
      q[0] = a3 - w.volume;
      // Point reflection r -> -r maps the wet part at -h onto the dry part at h.
      q[1] = w.moment.x(); q[2] = w.moment.y(); q[3] = w.moment.z();
      for (int f = 0; f < 6; ++f) q[4 + f] = a2 - w.area[f ^ 1];
    }
  }
}

}  // namespace wavecue::physics
