# roslm synth settings for the rover stages of config/recipe_rover2122.yaml: config/synth_rover5.yaml's
# kinds and wording revision 3, with 0.3 of the instructions in the terse register (rover.RoverWording:
# short sentences, "North 2. Pivot left 90. Pentagon, 2 m edges, 72-degree left turns, nose first.
# Home.", shapes named first and their turns, sizes and heading rules as short phrases). The rover dev suite's shape and
# square failures were mostly such short operator phrases, of which the earlier mixes had few
# (found through its categories).
# Decontaminated against the rover suites as well as the drone's held-out sets.
profile: rover
plans: 1500
wordings_per_plan: 2
scenarios_per_plan: 1
wording_revision: 3
terse_share: 0.3
rover:
  steps: {1: 0.18, 2: 0.18, 3: 0.18, 4: 0.14, 5: 0.12, 6: 0.1, 7: 0.06, 8: 0.04}
  kinds: {body: 0.08, world: 0.1, turn: 0.06, face: 0.04, shape: 0.17, course: 0.14, repeat: 0.07,
          detour: 0.07, return: 0.08, sweep: 0.07, spiral: 0.04, waypoints: 0.05, inspect: 0.04, scaled: 0.05,
          legs: 0.06}
  turns_deg: [30, 45, 60, 90, 90, 120, 135, 150, 180]
  repeat_kinds: [body, body, turn, world]
  lap_counts: [2, 3]
  world_retrace: true
  weaves: 0.35
  corner_looks: 0.25
