#pragma once
// Internal: the Simbody multibody model of the Stewart platform behind a plain interface.
// Simbody 3.7's headers do not compile as C++20 (ambiguous reversed operator== in SimTKcommon),
// so simbody_stewart.cpp is its own C++17 library and this header uses std types only: no
// Simbody, no Eigen, no wavecue header (conventions.hpp needs C++20's <numbers>).
// The public, Simbody-free API is include/wavecue/platsim/platform_model.hpp; the model and its
// maths are described there and in docs/platsim.md.
#include <array>
#include <memory>

namespace wavecue::platsim::detail {

using V3 = std::array<double, 3>;
using Inertia6 = std::array<double, 6>;  // xx, yy, zz, xy, xz, yz (kg m^2)

/// One rigid body: mass, centre of mass and inertia ABOUT ITS BODY ORIGIN, in body axes.
struct MassProps {
  double mass_kg = 0;
  V3 com_m{};
  Inertia6 inertia_origin{};
};

enum class IntegratorKind : int { kRungeKuttaMerson = 0, kRungeKutta3 = 1, kSemiExplicitEuler2 = 2 };

struct ModelSpec {
  std::array<V3, 6> b_F{};          // base joint centres in F (= Simbody Ground), m
  std::array<V3, 6> a_P{};          // platform joint centres in P, m
  std::array<V3, 6> home_axis_F{};  // leg directions at home (universal joint zero)
  MassProps platform;               // platform + payload, body frame P (origin: joint circle)
  MassProps cylinder;               // body frame: origin base joint centre, z along the leg
  MassProps rod;                    // body frame: origin platform joint centre, z along the leg
  double gravity_m_s2 = 9.80665;    // along +z of F (FRD: z down)
  V3 sensor_P_m{};                  // station of P where the specific force is reported
  IntegratorKind integrator = IntegratorKind::kRungeKuttaMerson;
  double accuracy = 1e-6;           // integrator accuracy (error-controlled ones)
  double constraint_tol = 1e-9;     // position projection tolerance
  double max_step_s = 1e-3;         // fixed step (SemiExplicitEuler2) / step cap
};

/// Leg trajectory within one step: each leg follows the quintic Hermite that joins
/// (l, l', l'') at t0 to (l, l', l'') at t1 (C2 across steps).
struct LegKnot {
  std::array<double, 6> l{}, v{}, a{};
};

struct RawSample {
  double t_s = 0;
  V3 p_FP_F{};                                // platform origin
  std::array<double, 9> R_FP{};               // row-major
  V3 v_FP_F{}, w_FP_F{}, a_FP_F{}, alpha_FP_F{};
  V3 a_FS_F{};                                // acceleration of the sensor station, in F
  std::array<double, 6> force_N{};            // prescribed-motion force of each slider (+ extends)
  std::array<double, 6> leg_m{};              // slider q (= joint-to-joint length)
  double loop_error_m = 0;                    // largest ball-joint separation
  bool ok = false;
};

class SimbodyStewart {
 public:
  explicit SimbodyStewart(const ModelSpec& spec);
  ~SimbodyStewart();
  SimbodyStewart(const SimbodyStewart&) = delete;
  SimbodyStewart& operator=(const SimbodyStewart&) = delete;

  /// Places the model at rest at the legs `k.l` (velocity / acceleration of k also used) at
  /// time t0, the platform at p_FP_F / quaternion q_FP (w,x,y,z) — a guess that Simbody's
  /// projection then closes to 1e-12 — and initialises the integrator. Returns the sample.
  const RawSample& reset(double t0_s, const LegKnot& k, const V3& p_FP_F,
                         const std::array<double, 4>& q_FP);
  /// Integrates to t1 with the legs following the Hermite from the previous knot to `k`.
  const RawSample& step_to(double t1_s, const LegKnot& k);
  const RawSample& sample() const;
  /// Integrator steps taken in total (diagnostics).
  long steps_taken() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wavecue::platsim::detail
