# roslm synth settings for the rover (robot.profile rover, the gv skills): compositional sequences of
# 1-6 independently drawn steps (body moves and slides, two-axis moves, world compass moves and
# diagonals, turns, compass headings, squares/rectangles/triangles/polygons turning or sliding,
# zig-zags, repetitions, detours, returns), worded from independent parts (ro_slm_ros/synthesis/rover.py).
# Decontaminated against the rover suites as well as the drone's held-out sets.
profile: rover
plans: 1500
wordings_per_plan: 2
scenarios_per_plan: 1
rover:
  steps: {1: 0.22, 2: 0.22, 3: 0.2, 4: 0.14, 5: 0.12, 6: 0.1}
