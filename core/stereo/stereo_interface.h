#pragma once
// The stereo pipeline (ISCC 2019) behind the generic pipeline interface
// (registered in registry/pipelines.cpp).
#include <memory>
#include <vector>

#include "framework/pipeline_interface.h"
#include "stereo/stereo_input.h"

namespace orchard::stereo {

std::unique_ptr<PipelineInterface> makeStereoPipelineInterface();
const PipelineInterface& stereoInterface();

// Frames already in memory (the demo, tests, the GUI) as a FrameSet.
std::unique_ptr<FrameSet> stereoFrameSet(std::vector<std::shared_ptr<const StereoInput>> inputs);

// Replaces the masks (and, where typed, the trunk's disparity) of `truth`
// with an annotation; cut-outs and disparity maps from files stay.
void applyAnnotation(StereoTruthImages& truth, const FrameTruth& annotation);

}  // namespace orchard::stereo
