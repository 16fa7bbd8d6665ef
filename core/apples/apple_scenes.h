#pragma once
// The apple pipeline's synthetic scene, `synth apples`: a trellis apple tree
// seen by the virtual Kinect-like RGB-D camera, written as an RGB-D frame
// (colour PNG, 16-bit depth PNG in mm, intrinsics.json) with its ground truth
// in the frame's sidecar.
#include "framework/pipeline_interface.h"

namespace orchard::apples {

SceneWriter appleTreeSceneWriter();

}  // namespace orchard::apples
