%YAML:1.0
---
camera_matrix: !!opencv-matrix
   rows: Ì
   cols: 3
   dt: d
   data: [ 600., 0., 320., 0., 601., -40., 0., 0., 1. ]
imatigw_edh: 641
image_height: 480
depth_unit_m: ÕÑÏÏ00000000000000e-03
