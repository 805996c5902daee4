// SeaPatch: sea samples on a moving grid and bilinear interpolation (sea.hpp).
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "wavecue/physics/sea.hpp"

namespace wavecue::physics {

SeaPatch::SeaPatch(std::size_t nx, std::size_t ny, double spacing_m) : nx_(nx), ny_(ny), d_(spacing_m) {
  if (nx < 2 || ny < 2 || nx * ny > 65536 || !(spacing_m > 0.0) || !std::isfinite(spacing_m))
    throw std::invalid_argument("SeaPatch: need 2 <= nx, ny, nx*ny <= 65536 and spacing > 0");
  x_.assign(nx * ny, 0.0);
  y_.assign(nx * ny, 0.0);
  for (auto& f : f_) f.assign(nx * ny, 0.0);
}

void SeaPatch::update(const Sea& sea, double cx, double cy, double heading, time_ns t) noexcept {
  cx_ = cx;
  cy_ = cy;
  c_ = std::cos(heading);
  s_ = std::sin(heading);
  const double u0 = -0.5 * static_cast<double>(nx_ - 1) * d_, v0 = -0.5 * static_cast<double>(ny_ - 1) * d_;
  for (std::size_t iy = 0; iy < ny_; ++iy)
    for (std::size_t ix = 0; ix < nx_; ++ix) {
      const double u = u0 + static_cast<double>(ix) * d_, v = v0 + static_cast<double>(iy) * d_;
      x_[iy * nx_ + ix] = cx + c_ * u - s_ * v;
      y_[iy * nx_ + ix] = cy + s_ * u + c_ * v;
    }
  sea.evaluate({nx_ * ny_, x_.data(), y_.data()}, t,
               {f_[0].data(), f_[1].data(), f_[2].data(), f_[3].data(), f_[4].data(), f_[5].data()});
}

std::size_t SeaPatch::interpolate(const SeaPoints& p, const SeaSamples& out) const noexcept {
  double* dst[6] = {out.eta_m, out.deta_dx, out.deta_dy, out.vx_W_m_s, out.vy_W_m_s, out.vz_W_m_s};
  const double inv = 1.0 / d_;
  const double gx_max = static_cast<double>(nx_ - 1), gy_max = static_cast<double>(ny_ - 1);
  std::size_t outside = 0;
  for (std::size_t i = 0; i < p.n; ++i) {
    const double dx = p.x_W[i] - cx_, dy = p.y_W[i] - cy_;
    double gu = (c_ * dx + s_ * dy) * inv + 0.5 * gx_max;
    double gv = (-s_ * dx + c_ * dy) * inv + 0.5 * gy_max;
    const bool in = gu >= 0.0 && gu <= gx_max && gv >= 0.0 && gv <= gy_max;
    outside += in ? 0u : 1u;
    gu = std::clamp(gu, 0.0, gx_max);
    gv = std::clamp(gv, 0.0, gy_max);
    const auto iu = std::min(static_cast<std::size_t>(gu), nx_ - 2);
    const auto iv = std::min(static_cast<std::size_t>(gv), ny_ - 2);
    const double fu = gu - static_cast<double>(iu), fv = gv - static_cast<double>(iv);
    const std::size_t k = iv * nx_ + iu;
    const double w00 = (1 - fu) * (1 - fv), w10 = fu * (1 - fv), w01 = (1 - fu) * fv, w11 = fu * fv;
    for (int q = 0; q < 6; ++q) {
      if (!dst[q]) continue;
      const double* f = f_[static_cast<std::size_t>(q)].data();
      dst[q][i] = w00 * f[k] + w10 * f[k + 1] + w01 * f[k + nx_] + w11 * f[k + nx_ + 1];
    }
  }
  return outside;
}

}  // namespace wavecue::physics
