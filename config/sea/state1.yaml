# WMO sea state 1: calm (rippled), Hs 0-0.1 m (mid value used). Wind sea: JONSWAP.
# Tp from the fully developed Pierson-Moskowitz relation Hs = 4 sqrt(alpha/5) g / wp^2
# (alpha = 0.0081), i.e. Tp = 5.0 s * sqrt(Hs / 1 m). Keys: docs/sea_hull.md.
sea:
  model: gerstner
  wind_m_s: [2.0, 0.0, 0.0]     # air velocity, W (NED); waves run downwind (north)
  current_m_s: [0.0, 0.0, 0.0]
  height_iterations: 2           # fixed-point iterations for the height at a fixed (x, y)
  state:
    spectrum: jonswap            # jonswap | pierson_moskowitz
    hs_m: 0.05
    tp_s: 1.12
    gamma: 3.3
    mean_direction_deg: 0.0      # waves travel TOWARDS this heading (0 = north, 90 = east)
    spreading_s: 8.0             # cos-2s directional spreading (0 = long-crested)
    components: 32               # 1..64
    seed: 1
    steepness_q: 0.5             # Finch's Q: 0 = sine waves, 1 = sharpest crests
    omega_min_factor: 0.6        # components span [0.6, 3] x omega_p
    omega_max_factor: 3.0
