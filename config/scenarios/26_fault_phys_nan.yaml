# The boat model refuses steps (NaN helm injected for 0.5 s at 15 kn): no new cue reaches the
# safety layer (never a NaN), its stale-input watchdog stops and parks the platform.
name: fault_phys_nan
description: "physics: NaN helm refused by the model for 0.5 s -> stale input -> stop, park"
duration_s: 18
input:
  kind: physics
  sea_state: 2
  helm:
    program: table
    rows:
      - {t_s: 0, throttle: 0.45, rudder_deg: 0}
      - {t_s: 4, throttle: 0.45, rudder_deg: 15}
faults:
  - {kind: helm_nan, from_s: 10.0, to_s: 10.5}
expect: {fault: stale_input, final_state: FAULT}
