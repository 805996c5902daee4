# Sea state 5 (config/sea/state5.yaml) with 14 m/s wind blowing
# towards 60 deg (from the south-west, across the waves), 15 kn straight: throttle 0.45, rudder 0.
name: phys_sea_state5
description: "physics: sea state 5, wind 14 m/s, steady throttle 0.45, rudder 0"
duration_s: 20
input:
  kind: physics
  sea_state: 5
  wind_m_s: 14
  wind_toward_deg: 60
  helm:
    program: table
    rows:
      - {t_s: 0, throttle: 0.45, rudder_deg: 0}
expect: {final_state: ENGAGED}
