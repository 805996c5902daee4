# Emulated legs for the main job (hil/main/run-main.sh): config/can/legs.yaml, but powered on
# where a parked platform is (the safety layer parks only from inside its box).
# matching config/platform/electric500.yaml (stroke 0.30 m, 0.40 m/s, 10 m/s^2).
leg:
  stroke_m: 0.30
  bandwidth_hz: 15.0             # position loop
  speed_bandwidth_hz: 80.0       # speed loop
  max_speed_m_s: 0.40
  max_accel_m_s2: 10.0
  quick_stop_decel_m_s2: 8.0     # 0x6085 quick-stop deceleration
  brake_decel_m_s2: 20.0         # holding brake when the power stage is off
  end_stop_fault_speed_m_s: 0.05
  soft_limit_margin_m: 0.010
  watchdog_ms: 20                # SYNC/RPDO silence before the drive quick-stops itself
                                 # (raised to 4 cycle periods if the cycle is stretched)
  step_s: 0.0002
initial_stroke_m: [0.0474, 0.0474, 0.0474, 0.0474, 0.0474, 0.0474]   # parked at the settled pose (z 0.12 m: legs 0.5974 m)
inject: []    # e.g. [{at_ms: 5000, leg: 2, kind: fault, param: 8976}]  (8976 = 0x2310)
