# Flat calm water, no wind, no current (the `float` manoeuvre and the Archimedes tests).
# Keys: docs/sea_hull.md. Vectors are in the world frame W (NED: x north, y east, z down).
sea:
  model: flat
  wind_m_s: [0.0, 0.0, 0.0]      # air velocity (blowing TOWARDS), W
  current_m_s: [0.0, 0.0, 0.0]   # water velocity (the paper's swell vector), W
