# roslm synth settings for the twelfth and thirteenth moves stages (config/recipe_moves_mean1819.yaml):
# config/synth_moves7.yaml's mix plus heights above home ("climb to 18 m", "descend to 4 m above
# the ground", "go back to your starting altitude": the altitude and altitude-back kinds, flown as
# one aw.fly_to to z = -height), under wording revision 2 (language.Realiser: a wide distance's
# half kept in the N-metre form, no bare terse turn that reads like a strafe; three-digit bearings,
# fractions of a turn, a count after a group, a slope's distance after its angle, simultaneous moves
# in any axis order, a leading "before", "start by ..., end by ...").
# Also diagonals by their bearing ("north-east 10 m", "forward-left 6 m": the diagonal-bearing
# kind) and half the square families said as operators say them (sampler.operator_squares: each
# square by its own sense and first leg, "clockwise from north", its legs then listed in the program).
# The dev suite's altitude, bearing-diagonal and two-square instructions had no such forms in the
# earlier mixes (found through the dev suite's categories).
# Settings not listed here keep their defaults (SynthConfig and SamplerConfig in ro_slm_ros/synthesis/).
compositional_share: 0.7
terse_share: 0.25
wording_revision: 2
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
  operator_squares: 0.5
