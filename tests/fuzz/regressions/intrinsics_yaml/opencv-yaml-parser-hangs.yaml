%YAML:1.ws: 3
   cols: 3
   dt: d
  1.0-
camera_matrix: !!oix
   rows: 000e3
 data: [ 600., 0., 320., 0., 601., 540., 0., 0., 1. ]
image_width: 6
80003
