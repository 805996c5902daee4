# Adversarial cue straight into the safety layer: noise, NaN/inf bursts, bang-bang, steps, stale.
name: hostile_seed1
description: "hostile cue generator (certify::Hostile), seed 1"
duration_s: 30
cue_delay_s: 0
input: {kind: hostile, seed: 1}
