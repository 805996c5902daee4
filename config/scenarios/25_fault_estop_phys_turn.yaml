# e-stop in the middle of the physics turn-15: category-1 stop within the limits, then disable.
name: estop_in_phys_turn
description: "physics: e-stop 6 s into the full-rudder turn: controlled stop, then disable"
duration_s: 16
input:
  kind: physics
  sea_state: 0
  helm: {program: manoeuvre, manoeuvre: turn-15, start_s: 37}
faults:
  - {kind: estop, from_s: 10.0, to_s: 10.001}
expect: {final_state: ESTOP}
