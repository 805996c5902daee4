#include "wavecue/physics/cube_clip.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "alloc_counter.hpp"

using namespace wavecue::physics;

namespace {

Eigen::Vector3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  Eigen::Vector3d v(g(rng), g(rng), g(rng));
  return v.normalized();
}

}  // namespace

TEST(CubeClip, KnownCases) {
  const double h = 0.2;
  // Level cube, centre on the surface: half volume, centroid h/4 below the centre (z down).
  for (auto f : {clip_cube, clip_cube_exact}) {
    const CubeClip c = f(h, {0, 0, 1}, 0.0);
    EXPECT_NEAR(c.volume_m3, h * h * h / 2, 1e-15);
    EXPECT_NEAR((c.centroid_B_m - Eigen::Vector3d(0, 0, h / 4)).norm(), 0.0, 1e-12);
    EXPECT_NEAR(c.wetted_area_m2[static_cast<int>(Face::PosZ)], h * h, 1e-15);   // bottom
    EXPECT_NEAR(c.wetted_area_m2[static_cast<int>(Face::NegZ)], 0.0, 1e-15);     // top
    for (Face s : {Face::PosX, Face::NegX, Face::PosY, Face::NegY})
      EXPECT_NEAR(c.wetted_area_m2[static_cast<int>(s)], h * h / 2, 1e-15);
  }
  // Fully wet / fully dry.
  EXPECT_EQ(clip_cube(h, Eigen::Vector3d(0.6, 0.0, 0.8), 0.2).volume_m3, h * h * h);
  EXPECT_EQ(clip_cube(h, {0, 0, 1}, -0.11).volume_m3, 0.0);
  // Cube standing on an edge (rotated 45 deg about x), water through its centre: half.
  const Eigen::Vector3d n = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitX()).inverse() * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(clip_cube(h, n, 0.0).volume_m3, h * h * h / 2, 1e-12);
  // Corner dipped along the diagonal: a tetrahedron of legs a: V = a^3/6.
  const Eigen::Vector3d d = Eigen::Vector3d(1, 1, 1).normalized();
  const double a = 0.05;  // legs from the corner (h/2, h/2, h/2)
  const double depth = -(d.dot(Eigen::Vector3d::Constant(h / 2)) - a / std::sqrt(3.0));
  EXPECT_NEAR(clip_cube(h, d, depth).volume_m3, a * a * a / 6, 1e-12);
  EXPECT_NEAR(clip_cube_exact(h, d, depth).volume_m3, a * a * a / 6, 1e-12);
  EXPECT_NEAR((clip_cube(h, d, depth).centroid_B_m - Eigen::Vector3d::Constant(h / 2 - a / 4)).norm(), 0.0, 1e-9);
}

TEST(CubeClip, FastAgreesWithExactOnRandomPlanes) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double h = 0.3;
  double worst_v_generic = 0, worst_c_generic = 0, worst_a_generic = 0;
  double worst_v_near = 0, worst_c_near = 0, worst_a_near = 0;
  int near_axis = 0;
  for (int i = 0; i < 200000; ++i) {
    Eigen::Vector3d n = random_unit(rng);
    // A third of the samples near an axis or a face diagonal (the level boat's case).
    if (i % 3 == 0) {
      const int a = i % 9 / 3;
      const double tiny = std::pow(10.0, -1.0 - 8.0 * (u(rng) + 1.0) / 2.0);  // 1e-1 .. 1e-9
      Eigen::Vector3d m = Eigen::Vector3d::Zero();
      m[a] = (u(rng) > 0 ? 1 : -1);
      m[(a + 1) % 3] = tiny * u(rng);
      if (i % 2) m[(a + 2) % 3] = tiny * u(rng);
      else m[(a + 2) % 3] = u(rng);
      n = m.normalized();
    }
    const double reach = 0.5 * h * n.cwiseAbs().sum();
    const double depth = reach * 1.05 * u(rng);
    const CubeClip f = clip_cube(h, n, depth), e = clip_cube_exact(h, n, depth);
    const bool generic = n.cwiseAbs().minCoeff() >= kClipEpsilon;
    const double dv = std::abs(f.volume_m3 - e.volume_m3) / (h * h * h);
    // Centroid compared through the first moment (finite as V -> 0), relative to h^4.
    const double dc = (f.centroid_B_m * f.volume_m3 - e.centroid_B_m * e.volume_m3).norm() / (h * h * h * h);
    double da = 0;
    for (std::size_t k = 0; k < kFaces; ++k) {
      da = std::max(da, std::abs(f.wetted_area_m2[k] - e.wetted_area_m2[k]) / (h * h));
    }
    if (generic) {
      worst_v_generic = std::max(worst_v_generic, dv);
      worst_c_generic = std::max(worst_c_generic, dc);
      worst_a_generic = std::max(worst_a_generic, da);
    } else {
      ++near_axis;
      worst_v_near = std::max(worst_v_near, dv);
      worst_c_near = std::max(worst_c_near, dc);
      worst_a_near = std::max(worst_a_near, da);
    }
  }
  RecordProperty("worst_volume_generic", std::to_string(worst_v_generic));
  std::printf("generic: dV/h^3 %.3g  dM/h^4 %.3g  dA/h^2 %.3g\n", worst_v_generic, worst_c_generic, worst_a_generic);
  std::printf("near-axis (%d): dV/h^3 %.3g  dM/h^4 %.3g  dA/h^2 %.3g\n", near_axis, worst_v_near, worst_c_near, worst_a_near);
  EXPECT_GT(near_axis, 10000);
  EXPECT_LT(worst_v_generic, 1e-9);
  EXPECT_LT(worst_c_generic, 1e-8);
  EXPECT_LT(worst_a_generic, 1e-9);
  EXPECT_LT(worst_v_near, 2e-4);
  EXPECT_LT(worst_c_near, 2e-4);
  EXPECT_LT(worst_a_near, 1e-9);
}

TEST(CubeClip, CentroidIsInsideTheWetPartAndVolumeIsMonotone) {
  std::mt19937_64 rng(5);
  const double h = 1.0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d n = random_unit(rng);
    double last = -1.0;
    for (double d = -1.0; d <= 1.0; d += 0.01) {
      const CubeClip c = clip_cube(h, n, d);
      EXPECT_GE(c.volume_m3, last - 1e-12);
      last = c.volume_m3;
      if (c.volume_m3 > 1e-9) {
        EXPECT_GE(d + n.dot(c.centroid_B_m), -1e-9);  // centroid is under water
        EXPECT_LE(c.centroid_B_m.cwiseAbs().maxCoeff(), h / 2 + 1e-12);
      }
    }
  }
}

TEST(CubeClip, WaterPlaneFromSeaAndNoAllocation) {
  // Level boat, surface at eta = 0.05 above calm, cube centre at z = 0 in W: depth 0.05.
  const CubeWaterPlane p = water_plane_at_cube(Eigen::Matrix3d::Identity(), {1, 2, 0}, 0.05, 0, 0);
  EXPECT_NEAR(p.depth_m, 0.05, 1e-15);
  EXPECT_NEAR((p.n_B - Eigen::Vector3d(0, 0, 1)).norm(), 0, 1e-15);
  // Rolled 90 deg to starboard: body +y points down (z_W), so the water normal is +y in B.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const CubeWaterPlane q = water_plane_at_cube(R, {0, 0, 0.1}, 0.0, 0, 0);
  EXPECT_NEAR((q.n_B - Eigen::Vector3d(0, 1, 0)).norm(), 0, 1e-12);
  wavecue::test::AllocationCounter alloc;
  double s = 0;
  for (int i = 0; i < 1000; ++i) s += clip_cube(0.1, p.n_B, 0.001 * i - 0.5).volume_m3;
  EXPECT_EQ(alloc.allocations(), 0u);
  EXPECT_GT(s, 0.0);
}
