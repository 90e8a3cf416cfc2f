%YAML:1.0
---
# The fridge door's handle: a bar across the door, longer and thicker than
# a tray's; the arm pulls it to open the door.
name: fridge-door-handle
shape: lying_bar
sizes:
  radius: [0.008, 0.03]
  length: [0.15, 0.50]
feature_points:
  - { name: left end, at: [-0.5, 0, 0] }
  - { name: right end, at: [0.5, 0, 0] }
# At its middle, from the front.
grasp:
  position: [0, 0, 0]
  rpy_degrees: [0, 90, 0]
