%YAML:1.0
---
K: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 600., 0., 320., 0., 601., 240., 0., 0., 1. ]
image_width: 640
image_height: 480
depth_scale: 2.0000000000000001e-04
