# Every experiment of ctlrl. The base of each entry is the dissertation's setting (profile
# `paper`); `profiles` override sizes only; `variants` are the curves or panels a figure compares.
# Validate and inspect with `ctlrl list` and `ctlrl show NAME --profile P`.
version: 1
experiments:
  chapter3-lqr:
    description: >-
      Classical baseline for Chapter 3 (beyond the dissertation): LQR on (3.14) linearised at
      the origin with the weights of (3.2), saturated to [-1, 1], score (3.15) from (pi, 0) on
      every system of Xi_plot
    figures: [lqr]
    system:
      name: xi-pendulum
      params: {x0: [pi, 0]}
    agent:
      algo: lqr
      params: {design: [0.5, 27.5]}
    protocol: {steps: 1000, checkpoint_every: 100}
    grid:
      xi1: {start: 0.05, stop: 0.95, num: 10}
      xi2: {start: 5.5, stop: 49.5, num: 45}
    seeds: [0]
    variants:
      nominal: {agent: {params: {design: [0.5, 27.5]}}}
      matched: {agent: {params: {design: matched}}}
    profiles:
      smoke:
        grid: {xi1: {num: 3}, xi2: {num: 10}}
      quick: {}
