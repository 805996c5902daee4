# Huge steps between opposite corners of the pose box (the legs' envelope shapes them).
name: steps_corners
description: "steps between opposite corners, 1 s each"
duration_s: 16
input:
  kind: steps
  hold_s: 1.0
  poses:
    - {pose_m_deg: [1, 1, 1, 1000, 1000, 1000]}
    - {pose_m_deg: [-1, -1, -1, -1000, -1000, -1000]}
    - {pose_m_deg: [1, -1, 1, -1000, 1000, -1000]}
    - {pose_m_deg: [0, 0, -1, 0, 0, 0]}
