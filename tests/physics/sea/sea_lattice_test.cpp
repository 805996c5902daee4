// SeaLattice (sea.hpp): the world-fixed, time-bracketed lattice against the direct evaluation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "alloc_counter.hpp"
#include "wavecue/physics/sea.hpp"

namespace wavecue::physics {
namespace {

GerstnerSea bench_sea() {  // the benchmark's sea: PM, Hs 1 m, Tp 5 s, 16 components
  SeaState s;
  s.hs_m = 1.0;
  s.components = 16;
  return GerstnerSea::from_state(s);
}

struct MaxErr {
  double eta = 0, v = 0;
};

// Random points in the rectangle, lattice vs direct at time t.
MaxErr compare(const Sea& sea, const SeaLattice& lat, time_ns t, double x0, double x1, double y0,
               double y1, std::mt19937& rng) {
  std::uniform_real_distribution<double> ux(x0, x1), uy(y0, y1);
  const std::size_t n = 400;
  std::vector<double> x(n), y(n), e(n), vx(n), vy(n), vz(n), ed(n), vxd(n), vyd(n), vzd(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = ux(rng);
    y[i] = uy(rng);
  }
  EXPECT_EQ(lat.interpolate({n, x.data(), y.data()},
                            {e.data(), nullptr, nullptr, vx.data(), vy.data(), vz.data()}),
            0u);
  sea.evaluate({n, x.data(), y.data()}, t,
               {ed.data(), nullptr, nullptr, vxd.data(), vyd.data(), vzd.data()});
  MaxErr m;
  for (std::size_t i = 0; i < n; ++i) {
    m.eta = std::max(m.eta, std::fabs(e[i] - ed[i]));
    m.v = std::max(m.v, std::hypot(vx[i] - vxd[i], vy[i] - vyd[i], vz[i] - vzd[i]));
  }
  return m;
}

// A moving, turning footprint over 3 s of 1 ms updates: the lattice stays within its stated
// bound of the direct evaluation at every checked step, and the steady-state work per update
// is about nodes / groups evaluations.
TEST(SeaLattice, WithinItsBoundOfTheDirectSeaWhileMoving) {
  const GerstnerSea sea = bench_sea();
  const double d = 0.35;
  const int G = 25;
  SeaLattice lat(d, 40, 40, kNsPerMs, G);
  const double hb = SeaLattice::height_bound_m(sea, d, lat.bracket_ns());
  const double vb = SeaLattice::velocity_bound_m_s(sea, d, lat.bracket_ns());
  std::printf("bounds: height %.2f mm, velocity %.2f mm/s\n", 1e3 * hb, 1e3 * vb);
  EXPECT_LT(hb, 0.005);
  std::mt19937 rng(7);
  MaxErr worst;
  std::size_t evals_total = 0, evals_max = 0, nodes = 0;
  for (int step = 0; step < 3000; ++step) {
    const time_ns t = 40 * kNsPerS + step * kNsPerMs;
    const double s = 0.001 * step;
    const double cx = 100.0 + 15.0 * s, cy = -30.0 + 4.0 * s * s;  // 15 m/s, curving
    std::size_t ev = 0;
    {
      test::AllocationCounter alloc;
      ev = lat.update(sea, cx - 4.0, cx + 4.0, cy - 2.5, cy + 2.5, t);
      EXPECT_EQ(alloc.allocations(), 0u);
    }
    ASSERT_TRUE(lat.valid());
    if (step > 0) {
      evals_total += ev;
      evals_max = std::max(evals_max, ev);
    }
    nodes = lat.window_nx() * lat.window_ny();
    if (step % 37 == 0) {
      const MaxErr m = compare(sea, lat, t, cx - 4.0, cx + 4.0, cy - 2.5, cy + 2.5, rng);
      worst.eta = std::max(worst.eta, m.eta);
      worst.v = std::max(worst.v, m.v);
    }
  }
  const double mean = static_cast<double>(evals_total) / 2999.0;
  std::printf("lattice vs direct: max |d eta| %.3f mm (bound %.2f), max |d v| %.3f mm/s "
              "(bound %.2f); %zu nodes, evaluations per update mean %.1f max %zu\n",
              1e3 * worst.eta, 1e3 * hb, 1e3 * worst.v, 1e3 * vb, nodes, mean, evals_max);
  EXPECT_LT(worst.eta, hb);
  EXPECT_LT(worst.v, vb);
  EXPECT_GT(worst.eta, 0.0);  // it is an approximation, not the direct sea
  // One group (one column of nodes) rolls per 1 ms update, plus the nodes entering.
  EXPECT_LT(mean, 2.5 * static_cast<double>(nodes) / G);
}

// The result is a pure function of (point, t): a lattice warmed along a path and a fresh one
// updated only at t give the same values bit for bit; so do updates with time going backwards.
TEST(SeaLattice, ResultDoesNotDependOnHistory) {
  const GerstnerSea sea = bench_sea();
  SeaLattice warm(0.3, 40, 40, kNsPerMs, 20), cold(0.3, 40, 40, kNsPerMs, 20);
  for (int k = 0; k < 500; ++k)
    warm.update(sea, 10.0 + 0.01 * k, 16.0 + 0.01 * k, -3.0, 1.0, 5 * kNsPerS + k * kNsPerMs);
  const time_ns t = 5 * kNsPerS + 499 * kNsPerMs;
  cold.update(sea, 14.0, 20.0, -2.0, 0.5, 3 * kNsPerS);  // elsewhere, earlier
  const std::size_t full = cold.update(sea, 14.99, 20.99, -3.0, 1.0, t);
  EXPECT_EQ(full, 2 * cold.window_nx() * cold.window_ny());  // all new: both samples each
  std::vector<double> x, y;
  for (double u = 15.0; u < 20.9; u += 0.17)
    for (double v = -2.9; v < 0.9; v += 0.13) {
      x.push_back(u);
      y.push_back(v);
    }
  const std::size_t n = x.size();
  std::vector<double> a(n), b(n), av(n), bv(n);
  warm.interpolate({n, x.data(), y.data()}, {a.data(), nullptr, nullptr, nullptr, nullptr, av.data()});
  cold.interpolate({n, x.data(), y.data()}, {b.data(), nullptr, nullptr, nullptr, nullptr, bv.data()});
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_EQ(a[i], b[i]) << i;
    ASSERT_EQ(av[i], bv[i]) << i;
  }
  // Same time again: nothing to evaluate.
  EXPECT_EQ(cold.update(sea, 14.99, 20.99, -3.0, 1.0, t), 0u);
}

TEST(SeaLattice, FlatSeaIsExactAndBadInputIsRefused) {
  FlatSea flat(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.5, -0.2, 0.0));
  SeaLattice lat(0.5, 10, 10, kNsPerMs, 10);
  EXPECT_GT(lat.update(flat, 0.0, 2.0, 0.0, 2.0, 0), 0u);
  double x[2] = {0.3, 1.7}, y[2] = {1.1, 0.2}, e[2], vx[2], vy[2];
  EXPECT_EQ(lat.interpolate({2, x, y}, {e, nullptr, nullptr, vx, vy, nullptr}), 0u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(e[i], 0.0);
    EXPECT_DOUBLE_EQ(vx[i], 0.5);
    EXPECT_DOUBLE_EQ(vy[i], -0.2);
  }
  double far_x[1] = {50.0}, far_y[1] = {0.0}, fe[1];
  EXPECT_EQ(lat.interpolate({1, far_x, far_y}, {fe, nullptr, nullptr, nullptr, nullptr, nullptr}), 1u);
  EXPECT_EQ(lat.update(flat, std::nan(""), 1.0, 0.0, 1.0, 0), 0u);
  EXPECT_FALSE(lat.valid());
  EXPECT_THROW(SeaLattice(0.0, 10, 10, kNsPerMs, 10), std::invalid_argument);
  EXPECT_THROW(SeaLattice(0.5, 1, 10, kNsPerMs, 10), std::invalid_argument);
  EXPECT_THROW(SeaLattice(0.5, 10, 10, 0, 10), std::invalid_argument);
  EXPECT_THROW(SeaLattice(0.5, 10, 10, kNsPerMs, 0), std::invalid_argument);
}

}  // namespace
}  // namespace wavecue::physics
