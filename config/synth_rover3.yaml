# roslm synth settings for the rover stages of config/recipe_rover_mean1516.yaml: config/synth_rover2.yaml's
# kinds, with a share moved from single moves, turns and headings (13 of 13 single and 9 of 10 frame
# tasks of the rover dev suite flown right) to shapes and the mission kinds (shape 2 of 12, square 4
# of 12 and mission 3 of 17 with the rover8 adapter at rank 32, self-correction on).
# Decontaminated against the rover suites as well as the drone's held-out sets.
profile: rover
plans: 1500
wordings_per_plan: 2
scenarios_per_plan: 1
rover:
  steps: {1: 0.18, 2: 0.18, 3: 0.18, 4: 0.14, 5: 0.12, 6: 0.1, 7: 0.06, 8: 0.04}
  kinds: {body: 0.12, world: 0.07, turn: 0.07, face: 0.04, shape: 0.12, course: 0.1, repeat: 0.07,
          detour: 0.05, return: 0.08, sweep: 0.08, spiral: 0.05, waypoints: 0.06, inspect: 0.04, scaled: 0.05}
