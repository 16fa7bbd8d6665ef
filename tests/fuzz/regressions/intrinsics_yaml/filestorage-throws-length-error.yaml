%YAML:1.0
---
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   : dtd
   data: [ 600., 0., 320., 0., image_height601., 240., 0., 0., 1.01., 240., 0., 0., 1. ]
imageüht: 400e-03
