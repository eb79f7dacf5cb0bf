# roslm synth settings for compositional synthesis (issue 13, point 2): most plans are sequences of
# 1-8 independently drawn steps (body, world, vertical, diagonal on two or three axes, slanted,
# turns, headings by name, shapes, repetitions, returns, retraces, references to earlier steps),
# worded from independent parts; the rest keep the square-pattern and simple families of
# config/synth.yaml. docs/synthesis-forms.md describes the forms and the grammar.
# Settings not listed here keep their defaults (SynthConfig and SamplerConfig in ro_slm_ros/synthesis/).
compositional_share: 0.7  # share of plans drawn as compositional sequences
simple_share: 0.3         # of the other plans: simple tasks; the rest are square patterns
program_style: blocks     # or "table": one literal table of steps and one fixed loop per program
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
  figure8_crossing: 0.8
