<?xml version="1.0"?>
<intrinsics>
  <rgb>
    <focal_length_x>525</focal_length_x>
    <focal_length_y>525</focal_length_y>
    <principal_point_x>319.5</principal_point_x>
    <principal_point_y>239.5</principal_point_y>
  </rgb>
  <depth>
    <z_multiplication_factor>0.001</z_multiplication_factor>
  </depth>
</intrinsics>
