# roslm synth settings for SFT stage 7: config/synth_squares.yaml with more of the patterns made of
# two squares (repeated, reversed, mirrored, shifted, at two altitudes, figure-8), whose second
# square the programs derive from the first in one line; figure-8s, which stage 6 still got wrong,
# most of all.
# Settings not listed here keep their defaults (SynthConfig and SamplerConfig in ro_slm_ros/synthesis/).
simple_share: 0.3
sampler:
  distance_m: [2, 12]
  square_families:
    square: 0.06
    square-heading: 0.24
    square-repeat: 0.1
    square-reverse: 0.12
    square-mirror: 0.12
    square-shift: 0.08
    square-altitudes: 0.08
    figure-8: 0.2
