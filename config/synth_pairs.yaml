# roslm synth settings for SFT stage 7: config/synth_squares.yaml with more of the patterns made of
# two squares (repeated, reversed, mirrored, shifted, at two altitudes, figure-8), whose second
# square the programs derive from the first in one line; figure-8s, which stage 6 still got wrong,
# most of all.
plans: 3000
simple_share: 0.3
wordings_per_plan: 2
scenarios_per_plan: 1
val_fraction: 0.08
keep_comments: false
ngram: 5
max_containment: 0.5
max_jaccard: 0.35
sampler:
  distance_m: [2, 12]
  turn_step_deg: 30
  diagonal_angles_deg: [30, 45, 60]
  simple_actions: {1: 0.15, 2: 0.35, 3: 0.2, 4: 0.15, 5: 0.15}
  square_families:
    square: 0.06
    square-heading: 0.24
    square-repeat: 0.1
    square-reverse: 0.12
    square-mirror: 0.12
    square-shift: 0.08
    square-altitudes: 0.08
    figure-8: 0.2
  frame_omission: 0.1
