#pragma once
// The stereo pipeline (ISCC 2019) behind the generic pipeline interface
// (registered in registry/pipelines.cpp).
#include <memory>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "framework/pipeline_interface.h"
#include "stereo/stereo_input.h"

namespace orchard::stereo {

std::unique_ptr<PipelineInterface> makeStereoPipelineInterface();
const PipelineInterface& stereoInterface();

// Frames already in memory (the demo, tests, the GUI) as a FrameSet.
std::unique_ptr<FrameSet> stereoFrameSet(std::vector<std::shared_ptr<const StereoInput>> inputs);

// Frames given as LEFT RIGHT on the command line: a file that is no first
// image by the naming rules, following one, is its partner.
std::vector<FrameFiles> pairUp(const std::vector<FrameFiles>& frames);
// The files a stereo frame takes beside its first image (--right, --calib).
std::vector<CompanionFile> stereoCompanions();

// A disparity map (px) as colours for `--dump-dir`: JET over 0 .. range,
// 0 dark blue, no disparity black.
cv::Mat disparityPicture(const cv::Mat& disparity, int range);
// One frame as the stereo pipeline loads it: the pair (rectified when its
// calibration says so), the truth images beside it and its sidecar's
// annotation. IoError naming the file.
std::shared_ptr<const StereoInput> loadStereoFrame(const FrameFiles& frame, std::vector<std::string>* filesRead);

// Replaces the masks (and, where typed, the trunk's disparity) of `truth`
// with an annotation; cut-outs and disparity maps from files stay.
void applyAnnotation(StereoTruthImages& truth, const FrameTruth& annotation);

}  // namespace orchard::stereo
