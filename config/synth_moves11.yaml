# roslm synth settings for the twenty-fourth to twenty-eighth moves stages (config/recipe_moves.yaml, recipe_moves_mean2425.yaml, recipe_moves2627.yaml):
# config/synth_moves10.yaml's mix with more repetition, and repeated groups of up to four steps,
# compass headings among them ("face east, go forward 6 m, face north and then go forward 6 m; do
# those four steps twice"; sampler.repeat_bodies), under wording revision 5 (language.Composer: a
# group's count only after it). The dev suite's repetition failures
# (a repeated pair or group of four flown as one repeated step, the rest once) had few such groups
# in the earlier mixes (found through its categories).
# Settings not listed here keep their defaults (SynthConfig and SamplerConfig in ro_slm_ros/synthesis/).
compositional_share: 0.64
terse_share: 0.25
wording_revision: 5
simple_share: 0.25
program_style: moves
sampler:
  distance_m: [2, 12]
  wide_distances: 0.25
  composition_steps: {1: 0.12, 2: 0.16, 3: 0.16, 4: 0.14, 5: 0.12, 6: 0.11, 7: 0.1, 8: 0.09}
  composition_kinds:
    body: 0.08
    world: 0.08
    vertical: 0.06
    diagonal-2-axis: 0.07
    diagonal-3-axis: 0.04
    slanted: 0.05
    turn: 0.07
    heading: 0.07
    shape: 0.13
    repetition: 0.17
    return-direct: 0.05
    return-point: 0.04
    retrace: 0.05
    retrace-one: 0.03
    return-heading: 0.03
    face-back: 0.03
    reference: 0.04
    altitude: 0.05
    altitude-back: 0.03
    diagonal-bearing: 0.04
  repeat_bodies: {move: 0.14, turn-move: 0.14, move-turn: 0.14, move-move: 0.26, move-move-move: 0.12,
                  move-turn-move: 0.06, heading-move-heading-move: 0.1, move-move-move-move: 0.04}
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
