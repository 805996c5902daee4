// Cube against a water plane: fast closed form and exact polyhedral reference (cube_clip.hpp).
#include "wavecue/physics/cube_clip.hpp"

#include <algorithm>
#include <cmath>

namespace wavecue::physics {

namespace {

// Region {t in [0,h]^3 : m.t < c} (m_i > 0): volume and first moment about t = 0, by
// inclusion-exclusion over the 8 corner simplices (cube_clip.hpp).
inline void corner3(double h, const double m[3], double c, double& V, double M[3]) noexcept {
  const double P = m[0] * m[1] * m[2];
  double v = 0.0, m0 = 0.0, m1 = 0.0, m2 = 0.0, q0 = 0.0, q1 = 0.0, q2 = 0.0;
  for (int b = 0; b < 8; ++b) {
    const double vx = (b & 1) ? h : 0.0, vy = (b & 2) ? h : 0.0, vz = (b & 4) ? h : 0.0;
    const double d = std::max(0.0, c - (m[0] * vx + m[1] * vy + m[2] * vz));
    const double sign = (((b & 1) + ((b >> 1) & 1) + ((b >> 2) & 1)) & 1) ? -1.0 : 1.0;
    const double d3 = sign * d * d * d, d4 = d3 * d;
    v += d3;
    m0 += vx * d3;
    m1 += vy * d3;
    m2 += vz * d3;
    q0 += d4;
    q1 += d4;
    q2 += d4;
  }
  V = v / (6.0 * P);
  M[0] = m0 / (6.0 * P) + q0 / (24.0 * P * m[0]);
  M[1] = m1 / (6.0 * P) + q1 / (24.0 * P * m[1]);
  M[2] = m2 / (6.0 * P) + q2 / (24.0 * P * m[2]);
}

// Region {t in [0,h]^2 : m.t < c}: area.
inline double corner2(double h, double ma, double mb, double c) noexcept {
  const double d00 = std::max(0.0, c), d10 = std::max(0.0, c - ma * h),
               d01 = std::max(0.0, c - mb * h), d11 = std::max(0.0, c - (ma + mb) * h);
  return (d00 * d00 - d10 * d10 - d01 * d01 + d11 * d11) / (2.0 * ma * mb);
}

inline double face_wet(double h, double na, double nb, double delta) noexcept {
  const double reach = 0.5 * h * (std::abs(na) + std::abs(nb));
  const double h2 = h * h;
  if (delta >= reach) return h2;
  if (delta <= -reach) return 0.0;
  const double ma = std::max(std::abs(na), kClipEpsilon), mb = std::max(std::abs(nb), kClipEpsilon);
  const double half = 0.5 * h * (ma + mb);
  const double a = delta >= 0.0 ? h2 - corner2(h, ma, mb, half - delta) : corner2(h, ma, mb, half + delta);
  return std::clamp(a, 0.0, h2);
}

}  // namespace

double clip_cube_volume(double h, const Eigen::Vector3d& n, double depth,
                        Eigen::Vector3d* centroid) noexcept {
  const double an[3] = {std::abs(n.x()), std::abs(n.y()), std::abs(n.z())};
  const double reach = 0.5 * h * (an[0] + an[1] + an[2]);
  const double vol = h * h * h;
  if (depth >= reach) {
    if (centroid) centroid->setZero();
    return vol;
  }
  if (depth <= -reach) {
    if (centroid) centroid->setZero();
    return 0.0;
  }
  const double m[3] = {std::max(an[0], kClipEpsilon), std::max(an[1], kClipEpsilon),
                       std::max(an[2], kClipEpsilon)};
  const double half = 0.5 * h * (m[0] + m[1] + m[2]);
  double V, M[3], w[3];
  if (depth >= 0.0) {
    // Wet is the larger part: compute the dry corner (t = 0 is the driest vertex) and subtract.
    double Vd, Md[3];
    corner3(h, m, half - depth, Vd, Md);
    V = vol - Vd;
    for (int i = 0; i < 3; ++i) M[i] = vol * 0.5 * h - Md[i];
    const double inv = V > 0.0 ? 1.0 / V : 0.0;
    for (int i = 0; i < 3; ++i) w[i] = M[i] * inv - 0.5 * h;
  } else {
    // Wet is the smaller part: the corner at the wettest vertex, t' = h - t.
    corner3(h, m, half + depth, V, M);
    const double inv = V > 0.0 ? 1.0 / V : 0.0;
    for (int i = 0; i < 3; ++i) w[i] = 0.5 * h - M[i] * inv;
  }
  if (centroid) {
    for (int i = 0; i < 3; ++i) (*centroid)[i] = n[i] >= 0.0 ? w[i] : -w[i];
    *centroid = centroid->cwiseMax(-0.5 * h).cwiseMin(0.5 * h);
  }
  return std::clamp(V, 0.0, vol);
}

CubeClip clip_cube(double h, const Eigen::Vector3d& n, double depth) noexcept {
  CubeClip r;
  r.volume_m3 = clip_cube_volume(h, n, depth, &r.centroid_B_m);
  for (std::size_t f = 0; f < kFaces; ++f) {
    const int a = static_cast<int>(f / 2);
    const double s = (f % 2 == 0) ? 0.5 * h : -0.5 * h;
    r.wetted_area_m2[f] = face_wet(h, n[(a + 1) % 3], n[(a + 2) % 3], depth + n[a] * s);
  }
  return r;
}

// ------------------------------------------------------------------ exact reference
namespace {

struct Poly {
  Eigen::Vector3d p[12];
  int n = 0;
};

Poly clip_poly(const Poly& in, const Eigen::Vector3d& nrm, double depth) noexcept {
  Poly out;
  for (int i = 0; i < in.n; ++i) {
    const Eigen::Vector3d& a = in.p[i];
    const Eigen::Vector3d& b = in.p[(i + 1) % in.n];
    const double fa = depth + nrm.dot(a), fb = depth + nrm.dot(b);
    if (fa >= 0.0) out.p[out.n++] = a;
    if ((fa >= 0.0) != (fb >= 0.0)) out.p[out.n++] = a + (b - a) * (fa / (fa - fb));
  }
  return out;
}

void integrate(const Poly& poly, double& V, Eigen::Vector3d& M) noexcept {
  for (int i = 1; i + 1 < poly.n; ++i) {
    const double v = poly.p[0].dot(poly.p[i].cross(poly.p[i + 1])) / 6.0;
    V += v;
    M += v * (poly.p[0] + poly.p[i] + poly.p[i + 1]) / 4.0;
  }
}

double area(const Poly& poly) noexcept {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (int i = 0; i < poly.n; ++i) s += poly.p[i].cross(poly.p[(i + 1) % poly.n]);
  return 0.5 * s.norm();
}

}  // namespace

CubeClip clip_cube_exact(double h, const Eigen::Vector3d& n, double depth) noexcept {
  CubeClip r;
  const double e = 0.5 * h;
  double V = 0.0;
  Eigen::Vector3d M = Eigen::Vector3d::Zero();
  for (std::size_t f = 0; f < kFaces; ++f) {
    const int a = static_cast<int>(f / 2), b = (a + 1) % 3, c = (a + 2) % 3;
    const double s = (f % 2 == 0) ? 1.0 : -1.0;
    static constexpr double kQuad[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    Poly face;
    face.n = 4;
    for (int q = 0; q < 4; ++q) {
      const int k = s > 0 ? q : 3 - q;  // counter-clockwise seen from outside
      Eigen::Vector3d p;
      p[a] = s * e;
      p[b] = kQuad[k][0] * e;
      p[c] = kQuad[k][1] * e;
      face.p[q] = p;
    }
    const Poly wet = clip_poly(face, n, depth);
    r.wetted_area_m2[f] = wet.n >= 3 ? area(wet) : 0.0;
    if (wet.n >= 3) integrate(wet, V, M);
  }
  // The cap: the plane's section of the cube, from the 12 edges' crossings.
  Poly cap;
  for (int a = 0; a < 3; ++a)
    for (int sb = -1; sb <= 1; sb += 2)
      for (int sc = -1; sc <= 1; sc += 2) {
        Eigen::Vector3d p0, p1;
        p0[a] = -e;
        p1[a] = e;
        p0[(a + 1) % 3] = p1[(a + 1) % 3] = sb * e;
        p0[(a + 2) % 3] = p1[(a + 2) % 3] = sc * e;
        const double f0 = depth + n.dot(p0), f1 = depth + n.dot(p1);
        if ((f0 > 0.0) == (f1 > 0.0) && f0 != 0.0 && f1 != 0.0) continue;
        const Eigen::Vector3d x = (f0 == f1) ? p0 : Eigen::Vector3d(p0 + (p1 - p0) * (f0 / (f0 - f1)));
        bool dup = false;
        for (int i = 0; i < cap.n; ++i) dup = dup || (cap.p[i] - x).norm() < 1e-12 * h;
        if (!dup && cap.n < 12) cap.p[cap.n++] = x;
      }
  if (cap.n >= 3) {
    Eigen::Vector3d ctr = Eigen::Vector3d::Zero();
    for (int i = 0; i < cap.n; ++i) ctr += cap.p[i];
    ctr /= cap.n;
    // Basis of the plane; order by angle so the polygon's normal is -n (out of the water body).
    const Eigen::Vector3d nn = n.normalized();
    Eigen::Vector3d u = nn.unitOrthogonal(), v = nn.cross(u);
    std::array<double, 12> ang{};
    for (int i = 0; i < cap.n; ++i) ang[i] = std::atan2((cap.p[i] - ctr).dot(v), (cap.p[i] - ctr).dot(u));
    // insertion sort by decreasing angle (clockwise about n = counter-clockwise about -n)
    for (int i = 1; i < cap.n; ++i)
      for (int j = i; j > 0 && ang[j - 1] < ang[j]; --j) {
        std::swap(ang[j - 1], ang[j]);
        std::swap(cap.p[j - 1], cap.p[j]);
      }
    integrate(cap, V, M);
  }
  r.volume_m3 = std::clamp(V, 0.0, h * h * h);
  r.centroid_B_m = V > 1e-300 ? Eigen::Vector3d(M / V) : Eigen::Vector3d::Zero();
  return r;
}

}  // namespace wavecue::physics
