name: fault_overrun
description: "waves; a burst of 50 overrun cycles at 9 s (more than 20 in the 1 s window)"
duration_s: 20
input: {kind: manoeuvre, manoeuvre: waves}
faults:
  - {kind: overrun, from_s: 9.0, to_s: 9.05}
expect: {fault: overrun, final_state: FAULT}
