# roslm synth settings for the rover stages of config/recipe_rover1920.yaml (not shipped):
# config/synth_rover5.yaml's kinds with more repetition, under wording revision 4 (rover.RoverWording:
# a group of two steps with its count after it, "...; do both twice", and "..., then the same
# again"), and repeats said as done once and then again a number of times ("..., and repeat that
# twice more"; rover.again_counts). The rover dev suite's repetition failures (a repeat said with
# "again" or with its count after a group, flown once or partly) had few such forms in the earlier
# mixes (found through its categories).
# Decontaminated against the rover suites as well as the drone's held-out sets.
profile: rover
plans: 1500
wordings_per_plan: 2
scenarios_per_plan: 1
wording_revision: 4
rover:
  steps: {1: 0.18, 2: 0.18, 3: 0.18, 4: 0.14, 5: 0.12, 6: 0.1, 7: 0.06, 8: 0.04}
  kinds: {body: 0.07, world: 0.08, turn: 0.06, face: 0.04, shape: 0.17, course: 0.14, repeat: 0.11,
          detour: 0.07, return: 0.08, sweep: 0.07, spiral: 0.04, waypoints: 0.05, inspect: 0.04, scaled: 0.05,
          legs: 0.06}
  turns_deg: [30, 45, 60, 90, 90, 120, 135, 150, 180]
  repeat_kinds: [body, body, turn, world]
  lap_counts: [2, 3]
  world_retrace: true
  weaves: 0.35
  corner_looks: 0.25
  again_counts: 0.35
