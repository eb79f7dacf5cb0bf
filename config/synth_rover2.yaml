# roslm synth settings for the rover stages of config/recipe_rover78.yaml: the mix of
# config/synth_rover.yaml plus the mission kinds that file does not draw, whose legs, counts or
# distances the operator leaves to be worked out: lawnmower sweeps of an area in lanes, outward
# square spirals, odom waypoints given from the start, inspection stops (turn to look and back), and
# moves given as a multiple of the one before ("then drive double that distance"). The rover dev
# suite's mission category (reasoning-heavy jobs of many actions) measures them.
# Decontaminated against the rover suites as well as the drone's held-out sets.
profile: rover
plans: 1500
wordings_per_plan: 2
scenarios_per_plan: 1
rover:
  steps: {1: 0.18, 2: 0.18, 3: 0.18, 4: 0.14, 5: 0.12, 6: 0.1, 7: 0.06, 8: 0.04}
  kinds: {body: 0.17, world: 0.09, turn: 0.09, face: 0.05, shape: 0.08, course: 0.1, repeat: 0.07,
          detour: 0.05, return: 0.08, sweep: 0.06, spiral: 0.04, waypoints: 0.05, inspect: 0.04, scaled: 0.05}
