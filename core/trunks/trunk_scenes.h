#pragma once
// The trunk pipeline's synthetic scene, `synth orchard`: a rendered orchard
// of the paper's Table I seen by the virtual ZED, written as a cloud and its
// ground-truth sidecar.
#include "framework/pipeline_interface.h"

namespace orchard::trunks {

SceneWriter orchardSceneWriter();

}  // namespace orchard::trunks
