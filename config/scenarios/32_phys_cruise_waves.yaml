# Paper manoeuvre 3 on physics: cruise-20 autopilot (speed and heading hold) in sea state 3.
name: phys_cruise_waves
description: "physics: 20 kn cruise (paper manoeuvre 3) in sea state 3 (its wind, config/sea/state3.yaml)"
duration_s: 22
input:
  kind: physics
  sea_state: 3
  helm: {program: manoeuvre, manoeuvre: cruise-20, start_s: 20}
expect: {final_state: ENGAGED}
