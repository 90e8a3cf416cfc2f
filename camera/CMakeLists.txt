# Stereo sources (libdc1394 Bumblebee, file pairs, synthetic scenes),
# calibration and rectification: filled by the camera issue.
