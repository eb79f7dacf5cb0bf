# roslm synth settings for the rover stages of config/recipe_rover2324.yaml: config/synth_rover5.yaml
# with 0.1 of the turning polygons looking aside and back at each corner instead of 0.25, and more
# laps: repeats are 0.09 of the steps (0.07) and 0.4 of them laps of a shape or course (0.2). On the
# rover dev suite the shipped adapter writes a look's extra turns into polygons that ask for none
# ("Pentagon, 2 m edges, left turns" flown with three turns a corner), and flies "a 2 m triangle
# twice round" or "a 2 m square three times" once or with one leg a lap, found through its shape
# and mission categories. Decontaminated against the rover suites as well as the drone's held-out sets.
profile: rover
plans: 1500
wordings_per_plan: 2
scenarios_per_plan: 1
wording_revision: 3
rover:
  steps: {1: 0.18, 2: 0.18, 3: 0.18, 4: 0.14, 5: 0.12, 6: 0.1, 7: 0.06, 8: 0.04}
  kinds: {body: 0.08, world: 0.1, turn: 0.06, face: 0.04, shape: 0.17, course: 0.14, repeat: 0.09,
          detour: 0.07, return: 0.08, sweep: 0.07, spiral: 0.04, waypoints: 0.05, inspect: 0.04, scaled: 0.05,
          legs: 0.06}
  turns_deg: [30, 45, 60, 90, 90, 120, 135, 150, 180]
  repeat_kinds: [body, body, turn, world]
  lap_counts: [2, 3]
  laps: 0.4
  world_retrace: true
  weaves: 0.35
  corner_looks: 0.1
