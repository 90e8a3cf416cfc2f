%YAML:1.0
---
# A bottle standing in the fridge: the synthetic one is 3.6 cm in radius and
# 28 cm high with its neck and cap (camera/simulator/scenes/fridge.json).
name: bottle
shape: standing_cylinder
sizes:
  radius: [0.02, 0.06]
  height: [0.15, 0.40]
feature_points:
  - { name: top centre, at: [0, 0, 1] }
  - { name: bottom centre, at: [0, 0, 0] }
  - { name: left edge at mid-height, at: [-1, 0, 0.5] }
  - { name: right edge at mid-height, at: [1, 0, 0.5] }
# Around the body at a third of its height, from the front, level.
grasp:
  position: [0, 0, 0.33]
  rpy_degrees: [0, 90, 0]
