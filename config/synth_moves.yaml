# roslm synth settings for the moves stages (config/recipe_moves.yaml): the mix of
# config/synth_compositional2.yaml written in the moves program style (each body-frame or vertical
# move one aw.move call, under the "moves" prompt), with a larger share of square patterns, because
# the dev suite's two-square category is the weakest after the compositional stages.
# Settings not listed here keep their defaults (SynthConfig and SamplerConfig in ro_slm_ros/synthesis/).
compositional_share: 0.7
simple_share: 0.25
program_style: moves
sampler:
  distance_m: [2, 12]
  composition_steps: {1: 0.14, 2: 0.17, 3: 0.16, 4: 0.14, 5: 0.12, 6: 0.1, 7: 0.09, 8: 0.08}
  composition_kinds:
    body: 0.1
    world: 0.1
    vertical: 0.06
    diagonal-2-axis: 0.08
    diagonal-3-axis: 0.05
    slanted: 0.06
    turn: 0.08
    heading: 0.07
    shape: 0.16
    repetition: 0.1
    return-direct: 0.05
    return-point: 0.04
    retrace: 0.04
    reference: 0.03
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
