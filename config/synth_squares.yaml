# roslm synth settings for SFT stage 4: config/synth.yaml with seed 1's plans tilted toward square
# patterns with heading rules, the part of the benchmark that stage 3 still got wrong most often.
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
    square: 0.08
    square-heading: 0.36
    square-repeat: 0.12
    square-reverse: 0.12
    square-mirror: 0.12
    square-shift: 0.06
    square-altitudes: 0.06
    figure-8: 0.08
  frame_omission: 0.1
