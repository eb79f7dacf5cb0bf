# roslm synth settings for the third moves stage (config/recipe_moves.yaml): the mix of
# config/synth_moves.yaml (moves program style, under the "moves" prompt) with a larger share of
# returns, plus the return kinds that file does not draw: one move undone ("come straight back"),
# a turn back to the start heading, and a turn to face back along the move just flown. Returns are
# the dev suite's weakest category after the second moves stage (2 of 25).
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
    diagonal-2-axis: 0.07
    diagonal-3-axis: 0.04
    slanted: 0.05
    turn: 0.07
    heading: 0.06
    shape: 0.14
    repetition: 0.09
    return-direct: 0.05
    return-point: 0.04
    retrace: 0.05
    retrace-one: 0.03
    return-heading: 0.03
    face-back: 0.03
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
