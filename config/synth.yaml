# roslm synth settings: the defaults in ro_slm_ros/synthesis/run.py written out, except distance_m.
plans: 3000               # distinct plans (by expected transitions)
simple_share: 0.5         # share of simple tasks; the rest are square patterns
wordings_per_plan: 2      # plain instructions per plan
scenarios_per_plan: 1     # real-world scenario rewrites per plan (F3)
val_fraction: 0.08        # share of plans (not wordings) held out for validation
keep_comments: false      # the paper strips comments from the code
ngram: 5                  # decontamination n-gram size
max_containment: 0.5      # exclude when this share of an instruction's n-grams is in one benchmark instruction
max_jaccard: 0.35         # or when the n-gram Jaccard similarity reaches this
sampler:
  distance_m: [2, 12]    # the paper's policy is 3-9 m; a model trained on it fails the benchmark's 10 m
  turn_step_deg: 30
  diagonal_angles_deg: [30, 45, 60]
  simple_actions: {1: 0.15, 2: 0.35, 3: 0.2, 4: 0.15, 5: 0.15}
  simple_kinds: {turn: 0.2, face: 0.12, world: 0.2, body: 0.25, vertical: 0.13, diagonal: 0.1}
  square_families:
    square: 0.25
    square-heading: 0.25
    square-repeat: 0.1
    square-reverse: 0.1
    square-mirror: 0.08
    square-shift: 0.08
    square-altitudes: 0.06
    figure-8: 0.08
  frame_omission: 0.1     # share of squares whose frame is left unsaid, as in some benchmark tasks
