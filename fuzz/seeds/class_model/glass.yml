%YAML:1.0
---
# A drinking glass: the synthetic one is 3.6 cm in radius and 12.6 cm high.
name: glass
shape: standing_cylinder
sizes:
  radius: [0.025, 0.06]
  height: [0.07, 0.18]
feature_points:
  - { name: rim centre, at: [0, 0, 1] }
  - { name: bottom centre, at: [0, 0, 0] }
  - { name: left edge at mid-height, at: [-1, 0, 0.5] }
  - { name: right edge at mid-height, at: [1, 0, 0.5] }
grasp:
  position: [0, 0, 0.5]
  rpy_degrees: [0, 90, 0]
