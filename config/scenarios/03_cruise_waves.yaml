name: cruise_waves
description: "20 kn cruise in waves (paper manoeuvre 3, with a synthetic sea)"
duration_s: 24
input: {kind: manoeuvre, manoeuvre: waves}
expect: {final_state: ENGAGED}
