name: feedback_lost_leg2
description: "turn; leg 2's drive stops answering at 9 s (feedback incomplete): quick stop, disable"
duration_s: 14
input: {kind: manoeuvre, manoeuvre: turn}
faults:
  - {kind: feedback_lost, leg: 2, from_s: 9.0, to_s: 14.0}
expect: {fault: feedback_lost, final_state: FAULT}
