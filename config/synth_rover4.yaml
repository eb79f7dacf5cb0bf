# roslm synth settings for the rover stages rover13 and rover14 of config/recipe_rover_mean1516.yaml:
# config/synth_rover3.yaml's kinds under wording revision 2 (rover.RoverWording: legs under one
# verb or as bare sentences, "N rounds of", short heading rules, fractions of a turn,
# "together", opening/closing-move orders), with compass moves in repeated groups, two or three
# laps of a shape, and turns of 30 to 150 degrees. The rover dev suite's failures of those kinds
# had no such forms in the earlier mixes (found through its categories).
# Decontaminated against the rover suites as well as the drone's held-out sets.
profile: rover
plans: 1500
wordings_per_plan: 2
scenarios_per_plan: 1
wording_revision: 2
rover:
  steps: {1: 0.18, 2: 0.18, 3: 0.18, 4: 0.14, 5: 0.12, 6: 0.1, 7: 0.06, 8: 0.04}
  kinds: {body: 0.1, world: 0.12, turn: 0.07, face: 0.04, shape: 0.12, course: 0.1, repeat: 0.07,
          detour: 0.05, return: 0.08, sweep: 0.08, spiral: 0.05, waypoints: 0.06, inspect: 0.04, scaled: 0.05,
          legs: 0.06}
  turns_deg: [30, 45, 60, 90, 90, 120, 135, 150, 180]
  repeat_kinds: [body, body, turn, world]
  lap_counts: [2, 3]
