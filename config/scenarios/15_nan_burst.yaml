# NaN bursts in the cue: a short one (15 cycles) is held over; a long one trips the stale watchdog.
name: nan_burst
description: "waves; NaN roll cue for 15 ms at 8 s (held) and for 100 ms at 12 s (stale fault)"
duration_s: 22
input: {kind: manoeuvre, manoeuvre: waves}
faults:
  - {kind: nan, from_s: 8.0, to_s: 8.015}
  - {kind: nan, from_s: 12.0, to_s: 12.1}
expect: {fault: stale_input, final_state: FAULT}
