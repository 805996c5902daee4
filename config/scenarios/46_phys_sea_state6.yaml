# Sea state 6 (config/sea/state6.yaml) with 18 m/s wind blowing
# towards 60 deg (from the south-west, across the waves), 15 kn straight: throttle 0.45, rudder 0.
name: phys_sea_state6
description: "physics: sea state 6, wind 18 m/s, steady throttle 0.45, rudder 0"
duration_s: 20
input:
  kind: physics
  sea_state: 6
  wind_m_s: 18
  wind_toward_deg: 60
  helm:
    program: table
    rows:
      - {t_s: 0, throttle: 0.45, rudder_deg: 0}
expect: {final_state: ENGAGED}
