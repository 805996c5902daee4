name: drive_fault_leg4
description: "acceleration; drive 4 reports a fault at 8 s: quick stop, disable"
duration_s: 14
input: {kind: manoeuvre, manoeuvre: acceleration}
faults:
  - {kind: drive_fault, leg: 4, from_s: 8.0, to_s: 8.5}
expect: {fault: drive_fault, final_state: FAULT}
