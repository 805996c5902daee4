// Cube against a water plane: fast closed form and exact polyhedral reference (cube_clip.hpp).
#include "wavecue/physics/cube_clip.hpp"

#include <algorithm>

#include <Eigen/Geometry>
#include <cmath>

namespace wavecue::physics {

namespace {

// F_d(s) = max(0, s)^d / d!  (F_0 = step).
inline double F(int d, double s) noexcept {
  if (s <= 0.0) return 0.0;
  switch (d) {
    case 0: return 1.0;
    case 1: return s;
    case 2: return 0.5 * s * s;
    case 3: return s * s * s / 6.0;
    default: return s * s * s * s / 24.0;
  }
}

// Region {t in [0,h]^D : m.t < c}, m_i >= 0, D = 2 or 3: measure (volume or area) and first
// moments about t = 0. Components below kClipEpsilon are treated as exactly zero (the region is
// a prism along them; the plane is evaluated at their mid-point), the others by
// inclusion-exclusion over the corners of the remaining dimensions (cube_clip.hpp).
template <int D>
inline double corner(double h, const double* m, double c, double* M) noexcept {
  int big[D];
  int nb = 0;
  double prod = 1.0, hk = 1.0;
  for (int i = 0; i < D; ++i) {
    if (m[i] >= kClipEpsilon) {
      big[nb++] = i;
      prod *= m[i];
    } else {
      c -= 0.5 * m[i] * h;
      hk *= h;
    }
  }
  double v = 0.0, mom[D] = {}, q[D] = {};
  for (int b = 0; b < (1 << nb); ++b) {
    double dv = c;
    int parity = 0;
    for (int j = 0; j < nb; ++j)
      if (b & (1 << j)) {
        dv -= m[big[j]] * h;
        parity ^= 1;
      }
    const double sign = parity ? -1.0 : 1.0;
    const double f = sign * F(nb, dv);
    v += f;
    if (M) {
      const double g = sign * F(nb + 1, dv);
      for (int j = 0; j < nb; ++j) {
        if (b & (1 << j)) mom[big[j]] += h * f;
        q[big[j]] += g;
      }
    }
  }
  const double vol = hk * v / prod;
  if (M) {
    for (int i = 0; i < D; ++i) M[i] = 0.5 * h * vol;  // prism dimensions: mid-point
    for (int j = 0; j < nb; ++j) {
      const int i = big[j];
      M[i] = hk * (mom[i] + q[i] / m[i]) / prod;
    }
  }
  return vol;
}

// Area of {t in [0,h]^2 : ma ta + mb tb < c}, exact for every ma, mb >= 0 (no cancellation):
// the integral over ta of clamp((c - ma ta) / mb, 0, h), a clamped linear function.
inline double dry_area(double h, double ma, double mb, double c) noexcept {
  if (ma > mb) std::swap(ma, mb);  // mb is the larger (> 0 for a unit normal's face pair or 0)
  if (mb <= 0.0) return c > 0.0 ? h * h : 0.0;
  auto g = [&](double t) { return (c - ma * t) / mb; };
  if (ma <= 0.0) return h * std::clamp(g(0.0), 0.0, h);
  const double t_full = std::clamp((c - mb * h) / ma, 0.0, h);  // g >= h before this
  const double t_zero = std::clamp(c / ma, 0.0, h);             // g <= 0 after this
  return h * t_full + (t_zero - t_full) * 0.5 * (g(t_full) + g(t_zero));
}

inline double face_wet(double h, double na, double nb, double delta) noexcept {
  const double reach = 0.5 * h * (std::abs(na) + std::abs(nb));
  const double h2 = h * h;
  if (delta >= reach) return h2;
  if (delta <= -reach) return 0.0;
  return std::clamp(h2 - dry_area(h, std::abs(na), std::abs(nb), reach - delta), 0.0, h2);
}

}  // namespace

double clip_cube_volume(double h, const Eigen::Vector3d& n, double depth,
                        Eigen::Vector3d* centroid) noexcept {
  const double m[3] = {std::abs(n.x()), std::abs(n.y()), std::abs(n.z())};
  const double reach = 0.5 * h * (m[0] + m[1] + m[2]);
  const double vol = h * h * h;
  if (depth >= reach) {
    if (centroid) centroid->setZero();
    return vol;
  }
  if (depth <= -reach) {
    if (centroid) centroid->setZero();
    return 0.0;
  }
  double V, M[3], w[3];
  if (depth >= 0.0) {
    // Wet is the larger part: compute the dry corner (t = 0 is the driest vertex) and subtract.
    double Md[3];
    const double Vd = corner<3>(h, m, reach - depth, Md);
    V = vol - Vd;
    for (int i = 0; i < 3; ++i) M[i] = vol * 0.5 * h - Md[i];
    const double inv = V > 0.0 ? 1.0 / V : 0.0;
    for (int i = 0; i < 3; ++i) w[i] = M[i] * inv - 0.5 * h;
  } else {
    // Wet is the smaller part: the corner at the wettest vertex, t' = h - t.
    V = corner<3>(h, m, reach + depth, M);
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
