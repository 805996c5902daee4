# Every axis at 3x its Table-1 limit at 2-7 Hz: far beyond what the platform can do.
name: sine_beyond
description: "6-axis sines at 3x the Table-1 box, 2-7 Hz"
duration_s: 15
input:
  kind: sine
  amplitude_m_deg: [0.25, 0.25, 0.25, 75, 75, 90]
  frequency_hz: [2, 3, 5, 7, 4, 6]
