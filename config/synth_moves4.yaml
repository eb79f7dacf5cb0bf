# roslm synth settings for the fourth moves stage (config/recipe_moves4.yaml), which continues the
# mean of the second and third stages: the mix of config/synth_moves3.yaml with the repetition share
# of config/synth_moves.yaml back and a little more of it (the third stage lost 5 of the dev suite's
# repetition tasks), the return kinds kept, and fewer shapes, whose share the dev suite's shape and
# two-square categories did not repay.
# Settings not listed here keep their defaults (SynthConfig and SamplerConfig in ro_slm_ros/synthesis/).
compositional_share: 0.7
simple_share: 0.25
program_style: moves
sampler:
  distance_m: [2, 12]
  composition_steps: {1: 0.12, 2: 0.16, 3: 0.16, 4: 0.14, 5: 0.12, 6: 0.11, 7: 0.1, 8: 0.09}
  composition_kinds:
    body: 0.1
    world: 0.1
    vertical: 0.06
    diagonal-2-axis: 0.07
    diagonal-3-axis: 0.04
    slanted: 0.05
    turn: 0.07
    heading: 0.06
    shape: 0.1
    repetition: 0.12
    return-direct: 0.05
    return-point: 0.04
    retrace: 0.05
    retrace-one: 0.03
    return-heading: 0.03
    face-back: 0.03
    reference: 0.04
  square_families:
    square: 0.06
    square-heading: 0.2
    square-repeat: 0.1
    square-reverse: 0.14
    square-mirror: 0.14
    square-shift: 0.08
    square-altitudes: 0.08
    figure-8: 0.2
  figure8_crossing: 0.8
