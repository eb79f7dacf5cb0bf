# roslm synth settings for the tenth and eleventh moves stages (config/recipe_moves_mean1819.yaml): config/synth_moves6.yaml's mix
# (terse register included), with a quarter of the single moves going half a metre, a metre and a
# half, or a distance beyond 12 m (sampler.wide_distances; tasks.WIDE_DISTANCES_M). The earlier mixes
# drew whole metres from 2 to 12 only, and the operator dev set's "twenty metres" and "one and a half
# metres" were flown as 2 m and 1 m.
# Settings not listed here keep their defaults (SynthConfig and SamplerConfig in ro_slm_ros/synthesis/).
compositional_share: 0.7
terse_share: 0.25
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
