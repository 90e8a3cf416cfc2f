%YAML:1.0
---
# The meal tray's handle, which the scenarios call "handle": a bar lying
# across the tray's front, 18 cm long and 1.1 cm in radius in the fridge scene.
name: handle
shape: lying_bar
sizes:
  radius: [0.005, 0.025]
  length: [0.08, 0.30]
feature_points:
  - { name: left end, at: [-0.5, 0, 0] }
  - { name: right end, at: [0.5, 0, 0] }
# At its middle, from above.
grasp:
  position: [0, 0, 0]
  rpy_degrees: [180, 0, 0]
