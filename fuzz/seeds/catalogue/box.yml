%YAML:1.0
---
# opencv-doc's box.png: the front face of a box of almond cookies
# ("Bastoncini"), the model; box_in_scene.png shows it among other boxes.
# Frame: origin at the model image's top-left corner, x along its width,
# y down along its height, z into the box; metres.
name: box
model:
  # ${FRIEND_VISION_DATA} is the opencv-doc sample folder, given at load time.
  image: "${FRIEND_VISION_DATA}/box.png"
  # The printed face of a 250 g cookie box is about 10 cm wide; its height
  # follows from the image's aspect ratio (324x223 px: 6.9 cm).
  width: 0.10
# The box itself: the front face and 3 cm of depth behind it.
box:
  min: [ 0.0, 0.0, 0.0 ]
  max: [ 0.10, 0.0688, 0.03 ]
