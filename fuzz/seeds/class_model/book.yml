%YAML:1.0
---
# A book standing on the shelf with its spine to the camera: 3.5-4.5 cm
# thick, 17-19 cm deep, 21-26 cm high in the library scene.
name: book
shape: box
sizes:
  width: [0.01, 0.10]
  depth: [0.10, 0.30]
  height: [0.12, 0.35]
feature_points:
  - { name: front top left, at: [-1, -1, 1] }
  - { name: front top right, at: [1, -1, 1] }
  - { name: front bottom left, at: [-1, -1, -1] }
  - { name: front bottom right, at: [1, -1, -1] }
# By its spine's top, pulled out towards the arm.
grasp:
  position: [0, -1, 0.8]
  rpy_degrees: [0, 90, 0]
