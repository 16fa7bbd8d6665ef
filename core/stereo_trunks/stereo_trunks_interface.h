#pragma once
// The stereo-trunks chain (stereo pair -> matcher -> cloud -> trunks) behind
// the generic pipeline interface (registered in registry/pipelines.cpp).
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "framework/pipeline_interface.h"
#include "trunks/trunk_eval.h"

namespace orchard::stereo_trunks {

std::unique_ptr<PipelineInterface> makeStereoTrunksPipelineInterface();

// The chain's evaluation of one run, as its interface accumulates and shows
// it: the accepted trunks against the truth's (Table II), and the left
// disparity against a true one (empty: none scored).
Evaluation evaluateChain(const std::vector<DetectedTrunk>& accepted, const FrameTruth& truth, double matchRadius,
                         const cv::Mat& disparity, const cv::Mat& trueDisparity, const std::string& matcher);

}  // namespace orchard::stereo_trunks
