# Duarry Brio 620 RIB with a Suzuki DF140 four-stroke (140 hp) — the boat of Casas et al.
# (GRAPP 2012), Table 2, read with the units below and calibrated (docs/physics.md, "Units" and
# "Calibration"). Every value here is checked at load (range, type; unknown keys refused).
#
# UNITS — Table 2 read literally in SI (every angular speed in rad/s) cannot work: k2*w alone
# exceeds the whole torque curve above ~25 rad/s, the engine cannot even idle, and 18.5 kg m^2
# would need ~40 s to spin up. The reading taken here:
#  * the tables keep Table 2's rpm on their x axis (converted to rad/s at load);
#  * in the engine equations (8)-(10) angular speed and acceleration are in REVOLUTIONS
#    (rev/s, rev/s^2): k2 [N m per rev/s], k3 and I [N m per rev/s^2]; the loader divides by
#    2 pi to get SI. 18.5 N m per rev/s^2 = 2.94 kg m^2: the engine spins up in ~3-4 s;
#  * the helix advance ratio C_a is per rpm OF THE PROPELLER: F = eta(rpm_h) * rpm_h * C_a,
#    rpm_h = differential_ratio * engine rpm. With Table 2's ratio 1 the thrust peaks at
#    ~4,500 rpm (eta falls to 0.2 at 7,000), so full throttle was SLOWER than 0.7; with the
#    DF140's real gearcase (2.59:1, ratio 0.386) the propeller stays below 2,400 rpm, where
#    eta ~ 0.86, and thrust rises with throttle: 5.0 kN at 6,000 rpm with C_a = 2.5.
hull:
  shape: rib
  voxel:
    target_cubes: 549            # the paper's setting; try 4000 or 20000
  regions:
    - {name: tubes, density_kg_m3: 150, inflatable: true}   # Table 2
    - {name: rigid, density_kg_m3: 500}                     # Table 2
  rib:
    length_m: 6.2
    beam_m: 2.5
    tube_diameter_m: 0.5
    deadrise_deg: 22
  point_masses:
    - {name: engine, mass_kg: 186, position_m: [-0.35, 0.0, -0.45]}   # DF140 on the transom
    - {name: crew, mass_kg: 160, position_m: [3.0, 0.0, -0.7]}        # two people at the console
  helix_point_m: [-0.35, 0.0, 0.25]     # propeller: behind the transom, below the keel line

forces:
  water_density_kg_m3: 1025
  air_density_kg_m3: 1.225
  air_drag_xyz: [0.8, 0.1, 0.6]    # CALIBRATED. Table 2: (8, 1, 6); see below
  water_drag_xyz: [0.2, 7, 1]      # CALIBRATED x. Table 2: (0.5, 7, 1); see docs/physics.md
  # Water drag ~ u (|u| + v0): v0 adds a linear part (addition: wave-radiation damping, so the
  # boat settles at rest; 2 % more drag at 40 kn). 0 = the paper's pure quadratic drag.
  water_drag_linear_speed_m_s: 0.5
  # Planing (additions to the paper; maths in include/wavecue/physics/forces.hpp eqs. 7-9,
  # docs/physics.md "Planing"). Every wetted bottom face is read as the piece of V bottom it
  # stands for: L = 1/2 rho C_L A |u_t| w+, w = inflow through a panel of the deadrise below,
  # force normal to that panel (lift ~ trim running straight; in a turn the outer half of the
  # V meets the side-slip flow and pushes the hull into the turn). 0 switches it off.
  planing_lift: 0.4                # CALIBRATED C_L per rad (was 2: trim 0.25 deg at 39 kn)
  planing_deadrise_deg: 22         # = hull.rib.deadrise_deg (0: flat faces, no side force)
  # Front faces of bottom steps (the lattice's forefoot/bow rise) carry lift
  # 1/2 rho C_L k A_front |u_t| (-u_x)+: bow-up moment on the hump, fades once planing.
  planing_step_lift: 4.0           # k, CALIBRATED (0: the bow stairs only drag)
  bottom_friction_coefficient: 0.0075  # C_f on wetted bottom faces: skin + spray + gearcase
  planing_angle_deg: 0.0          # built-in bottom angle of attack (0: lift from trim only)
  waterline_table_intervals: 16    # per-step waterline table (exact at the samples)
  shadow_range_m: 50               # wind-shadow rays reach this far

engine:
  full_throttle_torque_rpm_N_m: [[500, 50], [2000, 300], [5000, 500], [7000, 200]]  # Table 2
  constant_friction_N_m: 20              # Table 2 (k1)
  speed_friction_N_m_per_rev_s: 3.3      # CALIBRATED k2. Table 2: 2 (-> 6,700 rpm flat out)
  accel_friction_N_m_per_rev_s2: 0.1     # Table 2 (k3), read per rev/s^2
  inertia_N_m_per_rev_s2: 4.0            # CALIBRATED. Table 2: 18.5 (read per rev/s^2)
  idle_rpm: 800                          # addition: idle governor (throttle 0 holds 800 rpm)
  idle_governor_gain_N_m_per_rpm: 1.0
  rev_limit_rpm: 6300                    # DF140 limiter (no torque above)
  # Part throttle (the paper leaves tau(w, T) open): the throttle limits the air flow to
  # a = T^n of wide-open flow, so tau = min(tau_full(w), a P_full / w), P_full = peak of
  # tau_full w (262 kW here). T = 1 is Table 2 exactly. Replaces |T| tau_full, which made the
  # engine bistable at T 0.4-0.6 (engine.hpp). n = 2: a progressive throttle (idle ~ T < 0.15).
  throttle_air_flow_exponent: 2

propeller:
  steering_x_deg: [[-60, -1], [-30, -0.5], [0, 0], [30, 0.5], [60, 1]]     # Table 2 (x)
  steering_y_deg: [[-60, -1], [-30, -1], [0, -1], [30, -1], [60, -1]]      # Table 2 (y)
  max_rudder_deg: 60
  efficiency_rpm: [[500, 0.8], [2000, 0.9], [5000, 0.5], [7000, 0.2]]      # Table 2
  differential_ratio: 0.386              # CALIBRATED: DF140 gearcase 2.59:1. Table 2: 1
  advance_ratio_N_per_rpm: 2.5           # CALIBRATED, per propeller rpm. Table 2: 1.9
  reverse_factor: 0.6                    # addition: astern thrust = 0.6 x ahead
  neutral_throttle: 0.02                 # |throttle| below this: neutral
  # Engine trim (addition): thrust line tilted down aft by this angle (trimmed out: the thrust
  # pushes the transom down, bow up). A DF140 trims -4..+16 deg; a few deg out when planing.
  thrust_trim_deg: 6

driver:
  head_position_B_m: [2.6, 0.0, -1.55]   # standing at the console, head 1.55 m above the keel

environment:
  wind_W_m_s: [0, 0, 0]                  # velocity of the air (NED)
  swell_W_m_s: [0, 0, 0]                 # water current added to the sea's own velocity

initial:
  position_W_m: [0, 0, 0]                # B origin (transom keel) on the calm surface
  heading_deg: 0
  speed_kn: 0
  engine_rpm: 0                          # 0 = idle

limits:
  max_step_s: 0.005
  max_speed_m_s: 40
  max_rate_rad_s: 10
  max_depth_m: 10
