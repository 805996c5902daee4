// BoatModel: the force function of forces.hpp over SoA cube arrays, and the fixed-step
// integrator of integrator.hpp. No allocation after construction.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "wavecue/physics/boat.hpp"
#include "wavecue/physics/integrator.hpp"
#include "wavecue/physics/sea.hpp"
#include "wavecue/physics/waterline.hpp"

namespace wavecue::physics {

// Scratch arrays, one entry per cube, allocated once.
class ForceWorkspace {
 public:
  explicit ForceWorkspace(std::size_t n)
      : cx(n), cy(n), cz(n), xw(n), yw(n), zw(n), eta(n), svx(n), svy(n), svz(n),
        shadow(n, 0) {}
  std::vector<double> cx, cy, cz;       // cube centres relative to the CoM, B
  std::vector<double> xw, yw, zw;       // cube centres in W (this evaluation)
  std::vector<double> eta, svx, svy, svz;  // sea samples
  std::vector<std::uint8_t> shadow;     // bit f: wind zeroed on face f
  WaterlineTable table;
  double mass = 0.0;
  Eigen::Vector3d p_BCm = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I_B = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d I_B_inv = Eigen::Matrix3d::Identity();
};

namespace {


// Ray from o along unit d (W) against an oriented box; hit within [0, range]?
bool ray_hits_box(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double range,
                  const Obstacle& b) noexcept {
  const Eigen::Matrix3d Rt = b.q_WO.toRotationMatrix().transpose();
  const Eigen::Vector3d lo = Rt * (o - b.p_WO);
  const Eigen::Vector3d ld = Rt * d;
  double t0 = 0.0, t1 = range;
  for (int k = 0; k < 3; ++k) {
    const double e = b.half_extent_m[k];
    if (std::fabs(ld[k]) < 1e-12) {
      if (lo[k] < -e || lo[k] > e) return false;
      continue;
    }
    double ta = (-e - lo[k]) / ld[k], tb = (e - lo[k]) / ld[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

const char* to_string(StepStatus s) noexcept {
  switch (s) {
    case StepStatus::kOk: return "ok";
    case StepStatus::kBadInput: return "bad input (NaN/inf helm or bad dt)";
    case StepStatus::kNonFinite: return "non-finite force or state";
    case StepStatus::kBlowUp: return "state beyond sanity bounds";
  }
  return "?";
}

double BoatState::roll_rad() const noexcept {
  const Eigen::Matrix3d R = q_WB.toRotationMatrix();
  return std::atan2(R(2, 1), R(2, 2));
}
double BoatState::pitch_rad() const noexcept {
  const Eigen::Matrix3d R = q_WB.toRotationMatrix();
  return std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
}
double BoatState::yaw_rad() const noexcept {
  const Eigen::Matrix3d R = q_WB.toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

BoatModel::BoatModel(BoatConfig config, const Sea& sea)
    : cfg_(std::move(config)), sea_(&sea) {
  const HullCubes& c = cfg_.hull;
  const std::size_t n = c.size();
  if (n == 0) throw std::invalid_argument(cfg_.file + ": the hull has no cubes");
  if (c.helix_cube() >= n) throw std::invalid_argument(cfg_.file + ": no helix cube");
  ws_ = std::make_unique<ForceWorkspace>(n);
  ForceWorkspace& w = *ws_;
  // Mass properties from the hull (cubes incl. their own inertia, plus point masses).
  w.mass = c.total_mass_kg();
  w.p_BCm = c.p_BCm();
  w.I_B = c.I_Bcm_B();
  if (!(w.mass > 0.0)) throw std::invalid_argument(cfg_.file + ": total mass must be positive");
  w.I_B_inv = w.I_B.inverse();
  if (!w.I_B_inv.allFinite() || !(w.I_B.determinant() > 0.0))
    throw std::invalid_argument(cfg_.file + ": singular inertia");
  for (std::size_t i = 0; i < n; ++i) {
    w.cx[i] = c.x_B()[i] - w.p_BCm.x();
    w.cy[i] = c.y_B()[i] - w.p_BCm.y();
    w.cz[i] = c.z_B()[i] - w.p_BCm.z();
  }
  reset();
}

BoatModel::~BoatModel() = default;

double BoatModel::mass_kg() const noexcept { return ws_->mass; }
Eigen::Vector3d BoatModel::p_BCm() const noexcept { return ws_->p_BCm; }
Eigen::Matrix3d BoatModel::inertia_Cm_B() const noexcept { return ws_->I_B; }

void BoatModel::reset(const InitialState& s, time_ns t) noexcept {
  const Eigen::Quaterniond q =
      Eigen::AngleAxisd(s.yaw_rad, Eigen::Vector3d::UnitZ()) *
      Eigen::AngleAxisd(s.pitch_rad, Eigen::Vector3d::UnitY()) *
      Eigen::AngleAxisd(s.roll_rad, Eigen::Vector3d::UnitX());
  x_.q_WB = q.normalized();
  const Eigen::Matrix3d R = x_.q_WB.toRotationMatrix();
  x_.p_WC = s.p_WB + R * ws_->p_BCm;
  x_.w_WB_B = s.w_WB_B;
  const Eigen::Vector3d wr = s.w_WB_B.cross(ws_->p_BCm);
  const Eigen::Vector3d v_C_B = s.v_WB_B + wr;
  x_.v_WC_W = R * v_C_B;
  x_.engine_rad_s = s.engine_rpm > 0.0 ? rpm_to_rad_s(s.engine_rpm) : cfg_.engine.idle_rad_s;
  state_ = BoatState{};
  state_.t = t;
  ForceResult f;
  evaluate(x_, Helm{}, t, f);
  publish_state(f, Helm{});
}

void BoatModel::set_rigid_state(const RigidState& x, time_ns t) noexcept {
  if (!x.p_WC.allFinite() || !x.v_WC_W.allFinite() || !x.w_WB_B.allFinite() ||
      !x.q_WB.coeffs().allFinite() || !std::isfinite(x.engine_rad_s))
    return;
  x_ = x;
  x_.q_WB.normalize();
  state_.t = t;
  ForceResult f;
  evaluate(x_, state_.helm, t, f);
  publish_state(f, state_.helm);
}

void BoatModel::set_wind(const Eigen::Vector3d& v) noexcept {
  if (v.allFinite()) cfg_.wind_W_m_s = v;
}
void BoatModel::set_swell(const Eigen::Vector3d& v) noexcept {
  if (v.allFinite()) cfg_.swell_W_m_s = v;
}
void BoatModel::set_deflated(std::size_t cube, bool deflated) noexcept {
  cfg_.hull.set_deflated(cube, deflated);
}
void BoatModel::set_region_inflation(std::uint8_t region, double fraction) noexcept {
  if (std::isfinite(fraction)) cfg_.hull.set_region_inflation(region, fraction);
}
void BoatModel::set_obstacles(const Obstacle* o, std::size_t count) noexcept {
  n_obstacles_ = std::min(count, kMaxObstacles);
  for (std::size_t i = 0; i < n_obstacles_; ++i) obstacles_[i] = o[i];
}

void BoatModel::evaluate(const RigidState& x, const Helm& helm, time_ns t,
                         ForceResult& out) noexcept {
  ForceWorkspace& w = *ws_;
  const HullCubes& cubes = cfg_.hull;
  const ForceParams& P = cfg_.forces;
  const std::size_t n = cubes.size();
  const double a = cubes.edge_m();
  const Eigen::Matrix3d R = x.q_WB.toRotationMatrix();
  const Eigen::Matrix3d Rt = R.transpose();
  const Eigen::Vector3d n_B = Rt.col(2);  // world "down" in B
  w.table.build(a, n_B, P.table_intervals);

  // Pass 1: cube centres in W (vectorisable).
  {
    const double r00 = R(0, 0), r01 = R(0, 1), r02 = R(0, 2);
    const double r10 = R(1, 0), r11 = R(1, 1), r12 = R(1, 2);
    const double r20 = R(2, 0), r21 = R(2, 1), r22 = R(2, 2);
    const double px = x.p_WC.x(), py = x.p_WC.y(), pz = x.p_WC.z();
    const double* cx = w.cx.data();
    const double* cy = w.cy.data();
    const double* cz = w.cz.data();
    double* xw = w.xw.data();
    double* yw = w.yw.data();
    double* zw = w.zw.data();
    for (std::size_t i = 0; i < n; ++i) {
      xw[i] = px + r00 * cx[i] + r01 * cy[i] + r02 * cz[i];
      yw[i] = py + r10 * cx[i] + r11 * cy[i] + r12 * cz[i];
      zw[i] = pz + r20 * cx[i] + r21 * cy[i] + r22 * cz[i];
    }
  }
  // The sea at every cube.
  sea_->evaluate(SeaPoints{n, w.xw.data(), w.yw.data()}, t,
                 SeaSamples{w.eta.data(), nullptr, nullptr, w.svx.data(), w.svy.data(),
                            w.svz.data()});

  // Wind shadow (only when the scene has obstacles): ray along each exposed face normal.
  int shadowed = 0;
  if (n_obstacles_ > 0) {
    for (std::size_t i = 0; i < n; ++i) {
      std::uint8_t bits = 0;
      const Eigen::Vector3d c(w.xw[i], w.yw[i], w.zw[i]);
      for (int f = 0; f < 6; ++f) {
        if (!(cubes.exposed_faces()[i] & (1u << f))) continue;
        const double sgn = (f & 1) ? -1.0 : 1.0;
        const Eigen::Vector3d d = sgn * R.col(f >> 1);
        const Eigen::Vector3d o = c + 0.5 * a * d;
        for (std::size_t k = 0; k < n_obstacles_; ++k)
          if (ray_hits_box(o, d, P.shadow_range_m, obstacles_[k])) {
            bits = static_cast<std::uint8_t>(bits | (1u << f));
            ++shadowed;
            break;
          }
      }
      w.shadow[i] = bits;
    }
  }

  // Pass 2: per-cube buoyancy, air and water drag, lift.
  const Eigen::Vector3d v_C_B = Rt * x.v_WC_W;
  const Eigen::Vector3d om = x.w_WB_B;
  const Eigen::Vector3d wind_B = Rt * cfg_.wind_W_m_s;
  const Eigen::Vector3d swell_W = cfg_.swell_W_m_s;
  const double kw = 0.5 * P.water_density_kg_m3, ka = 0.5 * P.air_density_kg_m3;
  const double cwx = kw * P.water_drag[0], cwy = kw * P.water_drag[1], cwz = kw * P.water_drag[2];
  const double cax = ka * P.air_drag[0], cay = ka * P.air_drag[1], caz = ka * P.air_drag[2];
  const double cl = kw * P.planing_lift;
  const double sin_t0 = std::sin(P.planing_angle_rad);
  const double v0 = P.water_linear_speed_m_s;
  const double a2 = a * a;
  double sumV = 0.0;
  Eigen::Vector3d sumS = Eigen::Vector3d::Zero();
  Eigen::Vector3d Fw = Eigen::Vector3d::Zero(), Mw = Eigen::Vector3d::Zero();
  Eigen::Vector3d Fa = Eigen::Vector3d::Zero(), Ma = Eigen::Vector3d::Zero();
  Eigen::Vector3d Fl = Eigen::Vector3d::Zero(), Ml = Eigen::Vector3d::Zero();
  double helix_V = 0.0;
  double depth_sum = 0.0;
  const bool any_shadow = n_obstacles_ > 0;
  const std::uint8_t* faces = cubes.exposed_faces().data();
  const double* infl = cubes.inflation().data();
  const std::size_t helix = cubes.helix_cube();
  for (std::size_t i = 0; i < n; ++i) {
    double tab[WaterlineTable::kCols];
    const double depth = w.zw[i] + w.eta[i];
    depth_sum += depth;  // a NaN from the sea or the state shows up here
    w.table.lookup(depth, tab);
    const double cx = w.cx[i], cy = w.cy[i], cz = w.cz[i];
    const unsigned fm = faces[i];
    // Face exposure masks (1 = exposed).
    const double e0 = (fm & 1u) ? 1.0 : 0.0, e1 = (fm & 2u) ? 1.0 : 0.0;
    const double e2 = (fm & 4u) ? 1.0 : 0.0, e3 = (fm & 8u) ? 1.0 : 0.0;
    const double e4 = (fm & 16u) ? 1.0 : 0.0, e5 = (fm & 32u) ? 1.0 : 0.0;
    const double ws = infl[i];
    const double V = tab[0] * ws;
    sumV += V;
    sumS.x() += (cx * tab[0] + tab[1]) * ws;
    sumS.y() += (cy * tab[0] + tab[2]) * ws;
    sumS.z() += (cz * tab[0] + tab[3]) * ws;
    if (i == helix) helix_V = tab[0];
    // Velocity of the cube centre in B.
    const double vx = v_C_B.x() + om.y() * cz - om.z() * cy;
    const double vy = v_C_B.y() + om.z() * cx - om.x() * cz;
    const double vz = v_C_B.z() + om.x() * cy - om.y() * cx;
    // Apparent water velocity (swell + sea orbital - cube), in B.
    const double swx = w.svx[i] + swell_W.x(), swy = w.svy[i] + swell_W.y(),
                 swz = w.svz[i] + swell_W.z();
    const double ux = Rt(0, 0) * swx + Rt(0, 1) * swy + Rt(0, 2) * swz - vx;
    const double uy = Rt(1, 0) * swx + Rt(1, 1) * swy + Rt(1, 2) * swz - vy;
    const double uz = Rt(2, 0) * swx + Rt(2, 1) * swy + Rt(2, 2) * swz - vz;
    // F_k = -1/2 rho C (A+ min(u,0)^2 - A- max(u,0)^2): the face the flow hits is pushed in.
    // Water: u(|u| + v0) — quadratic, with a linear part below v0 (radiation damping).
    auto face = [v0](double c, double u, double ap, double an) {
      const double neg = std::min(u, 0.0), pos = std::max(u, 0.0);
      return -c * (ap * neg * (neg - v0) - an * pos * (pos + v0));
    };
    auto air_face = [](double c, double u, double ap, double an) {
      const double neg = std::min(u, 0.0), pos = std::max(u, 0.0);
      return -c * (ap * neg * neg - an * pos * pos);
    };
    const double Ap0 = e0 * tab[4], An0 = e1 * tab[5];
    const double Ap1 = e2 * tab[6], An1 = e3 * tab[7];
    const double Ap2 = e4 * tab[8], An2 = e5 * tab[9];
    const double fwx = face(cwx, ux, Ap0, An0);
    const double fwy = face(cwy, uy, Ap1, An1);
    const double fwz = face(cwz, uz, Ap2, An2);
    // Planing lift on the wetted bottom face (+z_B): up (-z_B), ~ |u_t| * inflow.
    const double ut = std::sqrt(ux * ux + uy * uy);
    const double flz = -cl * Ap2 * ut * std::max(-uz + sin_t0 * ut, 0.0);
    // Air: apparent wind (wind - cube), wind zeroed on shadowed faces.
    double fax, fay, faz;
    {
      const double bx = -vx, by = -vy, bz = -vz;  // no-wind apparent velocity
      const double Bp0 = e0 * (a2 - tab[4]), Bn0 = e1 * (a2 - tab[5]);
      const double Bp1 = e2 * (a2 - tab[6]), Bn1 = e3 * (a2 - tab[7]);
      const double Bp2 = e4 * (a2 - tab[8]), Bn2 = e5 * (a2 - tab[9]);
      if (!any_shadow) {
        fax = air_face(cax, wind_B.x() + bx, Bp0, Bn0);
        fay = air_face(cay, wind_B.y() + by, Bp1, Bn1);
        faz = air_face(caz, wind_B.z() + bz, Bp2, Bn2);
      } else {
        const unsigned sh = w.shadow[i];
        auto one = [&](double c, double wk, double bk, double ap, double an, unsigned fp,
                       unsigned fn) {
          const double up = (sh & fp) ? bk : wk + bk;   // apparent at the + face
          const double un = (sh & fn) ? bk : wk + bk;   // apparent at the - face
          const double neg = std::min(up, 0.0), pos = std::max(un, 0.0);
          return -c * (ap * neg * neg - an * pos * pos);
        };
        fax = one(cax, wind_B.x(), bx, Bp0, Bn0, 1u, 2u);
        fay = one(cay, wind_B.y(), by, Bp1, Bn1, 4u, 8u);
        faz = one(caz, wind_B.z(), bz, Bp2, Bn2, 16u, 32u);
      }
    }
    Fw.x() += fwx; Fw.y() += fwy; Fw.z() += fwz;
    Mw.x() += cy * fwz - cz * fwy;
    Mw.y() += cz * fwx - cx * fwz;
    Mw.z() += cx * fwy - cy * fwx;
    Fl.z() += flz;
    Ml.x() += cy * flz;
    Ml.y() -= cx * flz;
    Fa.x() += fax; Fa.y() += fay; Fa.z() += faz;
    Ma.x() += cy * faz - cz * fay;
    Ma.y() += cz * fax - cx * faz;
    Ma.z() += cx * fay - cy * fax;
  }

  ForceBreakdown& b = out.breakdown;
  const double g = P.gravity_m_s2;
  b.weight.F_B = w.mass * g * n_B;
  b.weight.M_B.setZero();
  const Eigen::Vector3d fb = -P.water_density_kg_m3 * g * n_B;  // per m^3, in B
  b.buoyancy.F_B = sumV * fb;
  b.buoyancy.M_B = sumS.cross(fb);
  b.air.F_B = Fa;
  b.air.M_B = Ma;
  b.water.F_B = Fw;
  b.water.M_B = Mw;
  b.lift.F_B = Fl;
  b.lift.M_B = Ml;
  // Propeller at the helix cube, scaled by how much of it is in the water (ventilation).
  const double helix_frac = std::clamp(helix_V / (a2 * a), 0.0, 1.0);
  // Applied at the configured propeller point (on the centre line), not the cube centre, so
  // a lattice with no cube on y = 0 keeps the thrust symmetric.
  const Eigen::Vector3d c_h = cubes.p_B_helix() - w.p_BCm;
  b.propeller.F_B = helix_frac * propeller_force_B(cfg_.engine, x.engine_rad_s, helm.throttle,
                                                   helm.rudder_rad);
  b.propeller.M_B = c_h.cross(b.propeller.F_B);
  b.submerged_volume_m3 = sumV;
  b.helix_submerged = helix_frac;
  b.shadowed_faces = shadowed;
  b.total.F_B = b.weight.F_B + b.buoyancy.F_B + b.air.F_B + b.water.F_B + b.lift.F_B +
                b.propeller.F_B;
  b.total.M_B = b.buoyancy.M_B + b.air.M_B + b.water.M_B + b.lift.M_B + b.propeller.M_B;
  out.F_W = R * b.total.F_B;
  if (!std::isfinite(depth_sum)) out.F_W.setConstant(std::numeric_limits<double>::quiet_NaN());
  out.M_B = b.total.M_B;
  out.engine_accel_rad_s2 = engine_accel(cfg_.engine, x.engine_rad_s, helm.throttle);
}

StepResult BoatModel::step(const Helm& helm_in, time_ns dt) noexcept {
  const double dts = to_seconds(dt);
  if (!std::isfinite(helm_in.throttle) || !std::isfinite(helm_in.rudder_rad) || dt <= 0 ||
      dts > cfg_.max_step_s) {
    ++refused_;
    return {StepStatus::kBadInput};
  }
  Helm helm{std::clamp(helm_in.throttle, -1.0, 1.0),
            std::clamp(helm_in.rudder_rad, -cfg_.engine.max_rudder_rad,
                       cfg_.engine.max_rudder_rad)};
  ForceResult f;
  evaluate(x_, helm, state_.t, f);
  if (!f.F_W.allFinite() || !f.M_B.allFinite() || !std::isfinite(f.engine_accel_rad_s2)) {
    ++refused_;
    return {StepStatus::kNonFinite};
  }
  RigidState next = x_;
  semi_implicit_euler_step(next, f, ws_->mass, ws_->I_B, ws_->I_B_inv, dts);
  const bool finite = next.p_WC.allFinite() && next.v_WC_W.allFinite() &&
                      next.w_WB_B.allFinite() && next.q_WB.coeffs().allFinite() &&
                      std::isfinite(next.engine_rad_s);
  if (!finite) {
    ++refused_;
    return {StepStatus::kNonFinite};
  }
  if (next.v_WC_W.norm() > cfg_.max_speed_m_s || next.w_WB_B.norm() > cfg_.max_rate_rad_s ||
      std::fabs(next.p_WC.z()) > cfg_.max_depth_m) {
    ++refused_;
    return {StepStatus::kBlowUp};
  }
  x_ = next;
  state_.t += dt;
  ++steps_;
  publish_state(f, helm);
  return {StepStatus::kOk};
}

void BoatModel::publish_state(const ForceResult& f, const Helm& h) noexcept {
  // Outputs for the state x_ at the new time, with the accelerations of the force evaluation
  // that produced it (the accelerations are those of the step just taken).
  const ForceWorkspace& w = *ws_;
  const Eigen::Matrix3d R = x_.q_WB.toRotationMatrix();
  const Eigen::Matrix3d Rt = R.transpose();
  const Eigen::Vector3d om_B = x_.w_WB_B;
  const Eigen::Vector3d alpha_B =
      w.I_B_inv * (f.M_B - om_B.cross(w.I_B * om_B));
  const Eigen::Vector3d a_C_W = f.F_W / w.mass;
  auto point_acc_B = [&](const Eigen::Vector3d& r_B) {  // r from CoM, B
    const Eigen::Vector3d t1 = alpha_B.cross(r_B);
    const Eigen::Vector3d wr = om_B.cross(r_B);
    const Eigen::Vector3d t2 = om_B.cross(wr);
    Eigen::Vector3d acc = Rt * a_C_W;
    acc += t1;
    acc += t2;
    return acc;
  };
  const Eigen::Vector3d r_BO = -w.p_BCm;               // B origin from CoM
  const Eigen::Vector3d r_H = cfg_.p_BH - w.p_BCm;     // head from CoM
  BoatState& s = state_;
  s.q_WB = x_.q_WB;
  s.p_WB = x_.p_WC + R * r_BO;
  s.w_WB_B = om_B;
  s.v_WB_B = Rt * x_.v_WC_W + om_B.cross(r_BO);
  s.v_WB_W = R * s.v_WB_B;
  s.a_WB_B = point_acc_B(r_BO);
  s.a_WB_W = R * s.a_WB_B;
  s.alpha_WB_B = alpha_B;
  s.engine_rad_s = x_.engine_rad_s;
  s.engine_rpm = rad_s_to_rpm(x_.engine_rad_s);
  s.helm = h;
  s.forces = f.breakdown;
  const Eigen::Vector3d a_H_B = point_acc_B(r_H);
  const Eigen::Vector3d g_B = Rt * Eigen::Vector3d(0.0, 0.0, cfg_.forces.gravity_m_s2);
  const Eigen::Vector3d f_H = a_H_B - g_B;
  MotionCue& c = s.cue;
  c.t = s.t;
  c.f_H_H = {f_H.x(), f_H.y(), f_H.z()};
  c.w_WH_H = {om_B.x(), om_B.y(), om_B.z()};
  c.alpha_WH_H = {alpha_B.x(), alpha_B.y(), alpha_B.z()};
  c.q_WH = {x_.q_WB.w(), x_.q_WB.x(), x_.q_WB.y(), x_.q_WB.z()};
}

}  // namespace wavecue::physics
