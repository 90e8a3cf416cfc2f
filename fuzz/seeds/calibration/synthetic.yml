%YAML:1.0
---
format_version: 1
calibration_id: synthetic-bumblebee2-1024x768
image_width: 1024
image_height: 768
board_cols: 0
board_rows: 0
square_size: 0.
rms: 0.
baseline: 1.2000000000000000e-01
focal_px: 820.
pairs_used: 0
K1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 820., 0., 5.1150000000000000e+02, 0., 820.,
       3.8350000000000000e+02, 0., 0., 1. ]
D1: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
K2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 820., 0., 5.1150000000000000e+02, 0., 820.,
       3.8350000000000000e+02, 0., 0., 1. ]
D2: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
R: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]
T: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -1.2000000000000000e-01, 0., 0. ]
E: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 0., 0., 0., 0., 0., 1.2000000000000000e-01, 0.,
       -1.2000000000000000e-01, 0. ]
F: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 0., 0., 0., 0., 0., 1.4634146341463414e-04, 0.,
       -1.4634146341463414e-04, 0. ]
R1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]
R2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]
P1: !!opencv-matrix
   rows: 3
   cols: 4
   dt: d
   data: [ 820., 0., 5.1150000000000000e+02, 0., 0., 820.,
       3.8350000000000000e+02, 0., 0., 0., 1., 0. ]
P2: !!opencv-matrix
   rows: 3
   cols: 4
   dt: d
   data: [ 820., 0., 5.1150000000000000e+02, -9.8399999999999991e+01, 0.,
       820., 3.8350000000000000e+02, 0., 0., 0., 1., 0. ]
Q: !!opencv-matrix
   rows: 4
   cols: 4
   dt: d
   data: [ 1., 0., 0., -5.1150000000000000e+02, 0., 1., 0.,
       -3.8350000000000000e+02, 0., 0., 0., 820., 0., 0.,
       8.3333333333333339e+00, 0. ]
