%YAML:1.0
---
# The meal tray: 22 cm wide, 26 cm deep and 2 cm high in the fridge scene.
name: tray
shape: box
sizes:
  width: [0.15, 0.50]
  depth: [0.15, 0.45]
  height: [0.005, 0.06]
feature_points:
  - { name: front top left, at: [-1, -1, 1] }
  - { name: front top right, at: [1, -1, 1] }
  - { name: back top left, at: [-1, 1, 1] }
  - { name: back top right, at: [1, 1, 1] }
# By its front edge's middle (where its handle is), from the front.
grasp:
  position: [0, -1, 0]
  rpy_degrees: [0, 90, 0]
