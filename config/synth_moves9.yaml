# roslm synth settings for the sixteenth to nineteenth moves stages (config/recipe_moves_mean1819.yaml):
# config/synth_moves8.yaml's mix under wording revision 3 (language.Composer: an absolute turn said
# with its side, "a further 30 degrees", returns "home", retraces of "both legs", repeats said by
# the figure they make ("in three 5 m steps", "four left turns, climbing 2 m after each one", a
# staircase), a heading as the condition of the move after it, two moves under one verb, a final
# heading said first, a spoken correction ("No wait, ... first"), "prior to both", a count of the
# steps, a no-op lead), equal-sided shapes that compute each leg's bearing in the program
# (start + side * exterior) and may start on an intercardinal bearing (a diamond), and more squares
# and shapes. The dev suite's heading, order, return, repetition, shape and square failures had no
# such forms in the earlier mixes (found through the dev suite's categories).
# Settings not listed here keep their defaults (SynthConfig and SamplerConfig in ro_slm_ros/synthesis/).
compositional_share: 0.64
terse_share: 0.25
wording_revision: 3
simple_share: 0.25
program_style: moves
sampler:
  distance_m: [2, 12]
  wide_distances: 0.25
  composition_steps: {1: 0.12, 2: 0.16, 3: 0.16, 4: 0.14, 5: 0.12, 6: 0.11, 7: 0.1, 8: 0.09}
  composition_kinds:
    body: 0.1
    world: 0.1
    vertical: 0.06
    diagonal-2-axis: 0.07
    diagonal-3-axis: 0.04
    slanted: 0.05
    turn: 0.07
    heading: 0.07
    shape: 0.13
    repetition: 0.12
    return-direct: 0.05
    return-point: 0.04
    retrace: 0.05
    retrace-one: 0.03
    return-heading: 0.03
    face-back: 0.03
    reference: 0.04
    altitude: 0.05
    altitude-back: 0.03
    diagonal-bearing: 0.05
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
  operator_squares: 0.7
  composition_shapes: {square: 0.2, rectangle: 0.25, triangle: 0.2, polygon: 0.2, zigzag: 0.15}
  shape_diagonal_starts: 0.3
  computed_bearings: true
