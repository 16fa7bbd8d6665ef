#pragma once
// A picture of one frame's apple results on its colour image, for --dump-dir
// and reports: P_r points tinted, clusters' Hough circles (yellow), stage 7's outline
// circles where they gave the diameter (cyan), apples as
// circles of their projected diameter (green) with their index, ground-truth
// boxes (blue: matched, red: missed, grey: reference balls) when given.
#include <opencv2/core/mat.hpp>

#include "apples/apple_eval.h"
#include "apples/apple_pipeline.h"

namespace orchard::apples {

// The frame's colour image: the RGB-D colour, else the organized cloud's rgb.
// Empty when the frame has neither (an unorganized cloud).
cv::Mat frameColorImage(const AppleFrame& frame);

// `truth` and `eval` may be null; eval (of this frame) tells matched boxes.
cv::Mat drawAppleOverlay(const AppleFrame& frame, const AppleTruthList* truth, const AppleEvaluation* eval);

}  // namespace orchard::apples
