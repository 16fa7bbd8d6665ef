%YAML:1.0
---
P1: !!opencv-matrix
   rows: 1
   cols: 12
   dt: d
   data: [ 700., 0., 320., 0., 0., 700., 240., 0., 0., 0., 1., 0. ]
P2: !!opencv-matrix
   rows: 1
   cols: 12
   dt: d
   data: [ 700., 0., 320., -84., 0., 700., 240., 0., 0., 0., 1., 0. ]
