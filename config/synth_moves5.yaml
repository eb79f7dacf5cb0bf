# roslm synth settings for the fifth moves stage (config/recipe_moves4.yaml), which continues the
# fourth: config/synth_moves4.yaml's mix, with repeated groups of every shape drawn by weight (a move
# then a turn, two or three moves, and a turn then a move), where the earlier stages drew mostly one
# move or a turn then a move. Repetition stays the dev suite's weakest category that gained nothing
# from the fourth stage (10 to 7 of 25), and its failures loop over one step of a stated pair.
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
  repeat_bodies: {move: 0.3, turn-move: 0.2, move-turn: 0.2, move-move: 0.22, move-move-move: 0.08}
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
