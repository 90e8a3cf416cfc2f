%YAML:1.0
---
# The synthetic microwave oven (camera/simulator/scenes/microwave.json): the
# textured model image low on the oven's back wall, the ROI is the oven's
# interior. The model image "scene:microwave" is the built-in scene's
# generated model texture (modelTexture(3141, 480x360)), made in memory by
# `serve` and `evaluate`; `friend-vision scene render microwave --out DIR`
# writes it as DIR/model.png.
# Frame: origin at the model image's top-left corner, x along its width,
# y down along its height, z into the wall; metres.
name: microwave
model:
  image: "scene:microwave"
  # model_image.size: 0.16 x 0.12 m (480x360 px, the same aspect): smaller
  # than the fridge's, as the oven's interior is 32 cm high and the model
  # must show below the ceiling from the rack and above the plate straight
  # ahead. It hangs right of the middle, 12 degrees off the straight
  # camera's axis: seen square on, a small label's turn is the planar
  # pose's weak point (1.5-2.2 degrees off at the centre of the view).
  width: 0.16
  height: 0.12
  # It hangs upright on the back wall: its pose keeps its y axis down.
  upright: true
# The interior, scene "container" min [-0.08, -0.16, 0.71], max [0.32, 0.16,
# 1.02], minus the model's top-left corner (centre [0.22, 0.03, 1.0185] less
# half its size: [0.14, -0.03, 1.0185]).
box:
  min: [ -0.22, -0.13, -0.3085 ]
  max: [ 0.18, 0.19, 0.0015 ]
# Its inner geometry, the obstacles the arm plans around (scene export): the
# scene's shell (microwave.json "surfaces") less the same corner. The right
# wall is the control panel's block. The open door is not a part: its angle
# is not the body's, and DefineROI sees only the body.
parts:
  - { name: left wall,  min: [ -0.25, -0.16, -0.3085 ], max: [ -0.22, 0.23, 0.0315 ] }
  - { name: right wall, min: [ 0.18, -0.16, -0.3085 ],  max: [ 0.31, 0.23, 0.0315 ] }
  - { name: ceiling,    min: [ -0.22, -0.16, -0.3085 ], max: [ 0.18, -0.13, 0.0015 ] }
  - { name: floor,      min: [ -0.22, 0.19, -0.3085 ],  max: [ 0.18, 0.23, 0.0015 ] }
  - { name: back wall,  min: [ -0.22, -0.13, 0.0015 ],  max: [ 0.18, 0.19, 0.0315 ] }
