// Sea evaluation speed (points/s) against component count and height iterations, and the
// per-cube clipping cost. Built, never run by ctest; figures in docs/sea_hull.md.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "wavecue/physics/cube_clip.hpp"
#include "wavecue/physics/sea.hpp"

using namespace wavecue;
using namespace wavecue::physics;

namespace {

struct Points {
  std::vector<double> x, y, eta, sx, sy, vx, vy, vz;
  explicit Points(std::size_t n) : x(n), y(n), eta(n), sx(n), sy(n), vx(n), vy(n), vz(n) {
    for (std::size_t i = 0; i < n; ++i) {  // a boat-sized patch, 7 m x 3 m
      x[i] = 100.0 + 7.0 * static_cast<double>(i % 97) / 97.0;
      y[i] = -40.0 + 3.0 * static_cast<double>(i / 97 % 31) / 31.0;
    }
  }
};

// args: points, components, iterations
void BM_Gerstner(benchmark::State& st) {
  const auto n = static_cast<std::size_t>(st.range(0));
  SeaState ss;
  ss.components = static_cast<int>(st.range(1));
  const GerstnerSea sea = GerstnerSea::from_state(ss, static_cast<int>(st.range(2)));
  Points p(n);
  time_ns t = 0;
  for (auto _ : st) {
    sea.evaluate({n, p.x.data(), p.y.data()}, t,
                 {p.eta.data(), p.sx.data(), p.sy.data(), p.vx.data(), p.vy.data(), p.vz.data()});
    benchmark::DoNotOptimize(p.eta.data());
    t += kNsPerMs;
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations()) * static_cast<std::int64_t>(n));
}
BENCHMARK(BM_Gerstner)
    ->ArgsProduct({{549, 20000}, {1, 8, 16, 32, 64}, {0, 2}})
    ->Unit(benchmark::kMicrosecond);

void BM_Flat(benchmark::State& st) {
  const auto n = static_cast<std::size_t>(st.range(0));
  const FlatSea sea;
  Points p(n);
  for (auto _ : st) {
    sea.evaluate({n, p.x.data(), p.y.data()}, 0,
                 {p.eta.data(), p.sx.data(), p.sy.data(), p.vx.data(), p.vy.data(), p.vz.data()});
    benchmark::DoNotOptimize(p.eta.data());
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations()) * static_cast<std::int64_t>(n));
}
BENCHMARK(BM_Flat)->Arg(20000)->Unit(benchmark::kMicrosecond);

// Fast and exact cube clipping on a waterline band of random planes.
template <bool kExact>
void BM_Clip(benchmark::State& st) {
  const std::size_t n = 4096;
  std::vector<Eigen::Vector3d> nn(n);
  std::vector<double> d(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 0.001 * static_cast<double>(i), b = 0.37 * static_cast<double>(i);
    nn[i] = Eigen::Vector3d(0.2 * std::sin(b), 0.2 * std::cos(a), 1.0).normalized();
    d[i] = 0.08 * std::sin(1.7 * static_cast<double>(i));  // mostly partially wet, h = 0.1
  }
  for (auto _ : st) {
    double s = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const CubeClip c = kExact ? clip_cube_exact(0.1, nn[i], d[i]) : clip_cube(0.1, nn[i], d[i]);
      s += c.volume_m3 + c.centroid_B_m.z() + c.wetted_area_m2[0];
    }
    benchmark::DoNotOptimize(s);
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations()) * static_cast<std::int64_t>(n));
}
BENCHMARK(BM_Clip<false>)->Name("BM_ClipFast")->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Clip<true>)->Name("BM_ClipExact")->Unit(benchmark::kMicrosecond);

}  // namespace

// The patch route: 36 x 16 nodes (7 m x 3 m at 0.2 m) updated per step, interpolated at n points.
static void BM_PatchUpdateAndInterpolate(benchmark::State& st) {
  const auto n = static_cast<std::size_t>(st.range(0));
  SeaState ss;
  ss.components = static_cast<int>(st.range(1));
  const GerstnerSea sea = GerstnerSea::from_state(ss, 2);
  SeaPatch patch(36, 16, 0.2);
  std::vector<double> x(n), y(n), eta(n), sx(n), sy(n), vx(n), vy(n), vz(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = 100.0 + 6.6 * static_cast<double>(i % 97) / 97.0 - 3.3;
    y[i] = -40.0 + 2.6 * static_cast<double>(i / 97 % 31) / 31.0 - 1.3;
  }
  time_ns t = 0;
  for (auto _ : st) {
    patch.update(sea, 100.0, -40.0, 0.3, t);
    patch.interpolate({n, x.data(), y.data()}, {eta.data(), sx.data(), sy.data(), vx.data(), vy.data(), vz.data()});
    benchmark::DoNotOptimize(eta.data());
    t += kNsPerMs;
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations()) * static_cast<std::int64_t>(n));
}
BENCHMARK(BM_PatchUpdateAndInterpolate)->ArgsProduct({{549, 20000}, {16, 32, 64}})->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
