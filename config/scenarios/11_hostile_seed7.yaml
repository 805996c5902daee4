name: hostile_seed7
description: "hostile cue generator (certify::Hostile), seed 7"
duration_s: 30
input: {kind: hostile, seed: 7}
