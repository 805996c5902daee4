# Actuator forces through the platform's Simbody model (src/platsim, docs/platsim.md) on the
# physics full-rudder turn: the boat model drives the washout, the safety layer emits the legs,
# and the legs are replayed through the multibody model with the 500 kg payload. Every leg's
# max |force| is checked against legs.force_limit_N of config/platform/dynamics.yaml (4 kN).
# Measured: 3.59 kN on legs 0/1 (90 % of the limit) at t = 2.51 s, when the layer leaves the
# engage ramp and catches the washout's tilt at ~410 deg/s^2 — harder on the legs than the turn.
name: forces_phys_turn
description: "physics: 15 kn full-rudder turn, leg forces through the platform model (limit 4 kN)"
duration_s: 28
input:
  kind: physics
  sea_state: 0
  helm: {program: manoeuvre, manoeuvre: turn-15, start_s: 37}
forces: {check: true}
expect: {final_state: ENGAGED}
