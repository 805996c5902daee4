name: estop_in_turn
description: "e-stop in the middle of the turn: category-1 stop within the limits, then disable"
duration_s: 16
input: {kind: manoeuvre, manoeuvre: turn}
faults:
  - {kind: estop, from_s: 10.0, to_s: 10.001}
expect: {final_state: ESTOP}
