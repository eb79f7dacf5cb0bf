# roslm synth settings for SFT stage 4: config/synth.yaml with seed 1's plans tilted toward square
# patterns with heading rules, the part of the benchmark that stage 3 still got wrong most often.
# Settings not listed here keep their defaults (SynthConfig and SamplerConfig in ro_slm_ros/synthesis/).
simple_share: 0.3
sampler:
  distance_m: [2, 12]
  square_families:
    square: 0.08
    square-heading: 0.36
    square-repeat: 0.12
    square-reverse: 0.12
    square-mirror: 0.12
    square-shift: 0.06
    square-altitudes: 0.06
    figure-8: 0.08
