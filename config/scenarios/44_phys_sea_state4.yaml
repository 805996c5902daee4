# Sea state 4 (config/sea/state4.yaml) with 10 m/s wind blowing
# towards 60 deg (from the south-west, across the waves), 15 kn straight: throttle 0.45, rudder 0.
name: phys_sea_state4
description: "physics: sea state 4, wind 10 m/s, steady throttle 0.45, rudder 0"
duration_s: 20
input:
  kind: physics
  sea_state: 4
  wind_m_s: 10
  wind_toward_deg: 60
  helm:
    program: table
    rows:
      - {t_s: 0, throttle: 0.45, rudder_deg: 0}
expect: {final_state: ENGAGED}
