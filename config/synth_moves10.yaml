# roslm synth settings for the twenty-second and twenty-third moves stages (config/recipe_moves_mean2223.yaml):
# config/synth_moves9.yaml's mix under wording revision 4 (language.Composer: a zig-zag's legs said
# by their own compass words, "alternately north-east and north-west"; no two steps said as one
# where a later step refers back by position) with squares and rectangles flown without turning
# on the drone's own axes or in the vertical plane (sampler.plane_shapes: "forward, right, back,
# left" as one table of legs flown by aw.move), and more zig-zags. The dev suite's square and shape
# failures (a square on the drone's axes after a turn written as world legs, a vertical square
# rejected, a zig-zag given a computed bearing) had no such forms in the earlier mixes.
# Settings not listed here keep their defaults (SynthConfig and SamplerConfig in ro_slm_ros/synthesis/).
compositional_share: 0.64
terse_share: 0.25
wording_revision: 4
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
  composition_shapes: {square: 0.2, rectangle: 0.25, triangle: 0.15, polygon: 0.18, zigzag: 0.22}
  shape_diagonal_starts: 0.3
  computed_bearings: true
  plane_shapes: 0.3
