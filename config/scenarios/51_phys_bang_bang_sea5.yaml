# Bang-bang helm in sea state 5 with 14 m/s wind: the hardest helm on a rough sea.
name: phys_bang_bang_sea5
description: "physics: full throttle, rudder +-full every 2 s, sea state 5, 14 m/s wind"
duration_s: 24
input:
  kind: physics
  sea_state: 5
  wind_m_s: 14
  wind_toward_deg: 0
  helm: {program: bang_bang, period_s: 2}
expect: {final_state: ENGAGED}
