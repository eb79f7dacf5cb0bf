# roslm synth settings for SFT stages 8 and 9: config/synth.yaml with three times as many diagonal
# moves among the simple actions (stage 7 wrote the wrong sign of `up` for the benchmark's top-left
# and bottom-right diagonals) and the two-square mix of config/synth_pairs.yaml for the square
# patterns. Stage 8 used this file at commit 11426d4, before figure8_crossing existed (an even split).
# Settings not listed here keep their defaults (SynthConfig and SamplerConfig in ro_slm_ros/synthesis/).
sampler:
  distance_m: [2, 12]    # the paper's policy is 3-9 m; a model trained on it fails the benchmark's 10 m
  simple_kinds: {turn: 0.16, face: 0.1, world: 0.16, body: 0.18, vertical: 0.1, diagonal: 0.3}
  square_families:
    square: 0.06
    square-heading: 0.24
    square-repeat: 0.1
    square-reverse: 0.12
    square-mirror: 0.12
    square-shift: 0.08
    square-altitudes: 0.08
    figure-8: 0.2
  figure8_crossing: 0.8   # most figure-8s go straight on through the crossing, as the figure is flown
