# Explicit components: a long swell from the south-west plus a short wind chop, a 0.5 kn
# current to the east. Keys: docs/sea_hull.md.
sea:
  model: gerstner
  wind_m_s: [6.0, 2.0, 0.0]
  current_m_s: [0.0, 0.26, 0.0]
  height_iterations: 2
  components:
    - {amplitude_m: 0.6, wavelength_m: 80.0, direction_deg: 45.0, phase_deg: 0.0, steepness: 0.8}
    - {amplitude_m: 0.25, wavelength_m: 25.0, direction_deg: 10.0, phase_deg: 90.0, steepness: 0.6}
    - {amplitude_m: 0.1, wavelength_m: 9.0, direction_deg: -20.0, phase_deg: 200.0, steepness: 0.5}
