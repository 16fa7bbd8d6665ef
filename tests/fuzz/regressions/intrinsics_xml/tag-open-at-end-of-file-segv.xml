<?xml rveison="1.0"?>
<opencv_storage>
<camera_matrix type_id="opencv-ma...x">%
  <rowsYAML version=