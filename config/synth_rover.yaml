# roslm synth settings for the rover (robot.profile rover, the gv skills): compositional sequences of
# 1-8 independently drawn steps (body moves and slides, two-axis moves, world compass moves and
# diagonals, turns, compass headings, squares/rectangles/triangles/polygons turning or sliding,
# zig-zags, repetitions, detours, returns), worded from independent parts (ro_slm_ros/synthesis/rover.py).
# Against the sampler's defaults, longer sequences and a larger share of shapes, detours and returns:
# the rover dev suite's weakest categories after the fourth stage.
# Decontaminated against the rover suites as well as the drone's held-out sets.
profile: rover
plans: 1500
wordings_per_plan: 2
scenarios_per_plan: 1
rover:
  steps: {1: 0.16, 2: 0.18, 3: 0.18, 4: 0.14, 5: 0.12, 6: 0.1, 7: 0.07, 8: 0.05}
  kinds: {body: 0.22, world: 0.12, turn: 0.12, face: 0.07, shape: 0.11, course: 0.13, repeat: 0.08,
          detour: 0.07, return: 0.08}
