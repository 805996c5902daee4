# Scripted helm for the buoy circuit (paper section 4.2, shortened to ~50 s of sim):
# acceleration, a slalom through one line of buoys (30 m spacing, ~3 s apart at
# 20 kn), a 180 deg turn at the end, cruise back along the other line, braking inside it.
# Open loop (time -> throttle, rudder), so the track is what this helm makes of it.
helm_scenario:
  interpolation: linear
  points:
    - {t_s: 0.0, throttle: 0.00, rudder_deg: 0.0}
    - {t_s: 1.0, throttle: 0.00, rudder_deg: 0.0}
    - {t_s: 3.0, throttle: 0.90, rudder_deg: 0.0}
    - {t_s: 8.0, throttle: 0.90, rudder_deg: 0.0}
    - {t_s: 9.0, throttle: 0.60, rudder_deg: 0.0}
    - {t_s: 9.5, throttle: 0.60, rudder_deg: 12.0}
    - {t_s: 11.5, throttle: 0.60, rudder_deg: 12.0}
    - {t_s: 12.5, throttle: 0.60, rudder_deg: -12.0}
    - {t_s: 14.5, throttle: 0.60, rudder_deg: -12.0}
    - {t_s: 15.5, throttle: 0.60, rudder_deg: 12.0}
    - {t_s: 17.5, throttle: 0.60, rudder_deg: 12.0}
    - {t_s: 18.5, throttle: 0.60, rudder_deg: -12.0}
    - {t_s: 20.5, throttle: 0.60, rudder_deg: -12.0}
    - {t_s: 21.5, throttle: 0.60, rudder_deg: 12.0}
    - {t_s: 23.5, throttle: 0.60, rudder_deg: 12.0}
    - {t_s: 24.5, throttle: 0.60, rudder_deg: -12.0}
    - {t_s: 26.5, throttle: 0.60, rudder_deg: -12.0}
    - {t_s: 27.5, throttle: 0.60, rudder_deg: 0.0}
    - {t_s: 28.5, throttle: 0.70, rudder_deg: 30.0}
    - {t_s: 36.0, throttle: 0.70, rudder_deg: 30.0}
    - {t_s: 37.0, throttle: 0.80, rudder_deg: 0.0}
    - {t_s: 42.0, throttle: 0.80, rudder_deg: 0.0}
    - {t_s: 43.0, throttle: -0.60, rudder_deg: 0.0}
    - {t_s: 47.0, throttle: -0.60, rudder_deg: 0.0}
    - {t_s: 48.0, throttle: 0.00, rudder_deg: 0.0}
    - {t_s: 52.0, throttle: 0.00, rudder_deg: 0.0}
