// The ISCC 2019 segmentation of one image, its stages in order.
#include <opencv2/imgproc.hpp>

#include "stereo/trunk_segmentation.h"

namespace orchard::stereo {

SegmentationParams SegmentationParams::from(const ParamSet& v) {
  return {ContrastBankParams::bindings().read(v), ValleyParams::bindings().read(v), NmsParams::bindings().read(v),
          BrightParams::bindings().read(v),       MadParams::bindings().read(v),    SkyParams::bindings().read(v),
          ContinuityParams::bindings().read(v)};
}

ParamSpecList SegmentationParams::specs() {
  ParamSpecList out;
  for (const ParamSpecList* l : {&ContrastBankParams::specs(), &ValleyParams::specs(), &NmsParams::specs(),
                                 &BrightParams::specs(), &MadParams::specs(), &SkyParams::specs(),
                                 &ContinuityParams::specs()})
    out.insert(out.end(), l->begin(), l->end());
  return out;
}

void segmentBank(Segmentation& seg, const cv::Mat& bgr, const ContrastBankParams& p, const CancelToken& cancel) {
  cv::cvtColor(bgr, seg.grey, cv::COLOR_BGR2GRAY);  // BT.601 luma: the paper gives no convolution input
  seg.bands = contrastCurves(seg.grey, p, cancel);
}

void segmentValleys(Segmentation& seg, const ValleyParams& p) { seg.valleys = valleyBoxes(seg.bands, p); }

void segmentNms(Segmentation& seg, const NmsParams& p) { seg.boxes = suppressOverlaps(seg.valleys, p); }

void segmentBright(Segmentation& seg, const cv::Mat& bgr, const BrightParams& p) {
  BrightResult r = removeBrightPoints(bgr, seg.boxes, p);
  seg.afterBright = std::move(r.kept);
  seg.brightRemoved = std::move(r.removed);
}

void segmentMad(Segmentation& seg, const cv::Mat& bgr, const MadParams& p) {
  seg.madRejected = madRejects(bgr, seg.afterBright, p);
  seg.afterMad = seg.afterBright & ~seg.madRejected;
}

void segmentSky(Segmentation& seg, const cv::Mat& bgr, const SkyParams& p) {
  seg.sky = skyDiscard(bgr, p);
  seg.beforeContinuity = seg.afterMad & ~seg.sky;
}

void segmentContinuity(Segmentation& seg, const ContinuityParams& p) {
  seg.mask = verticalContinuity(seg.beforeContinuity, p);
  seg.continuityCut = seg.beforeContinuity & ~seg.mask;
  seg.borderRow = std::clamp(static_cast<int>(std::lround(p.gamma * seg.mask.rows)), 0, seg.mask.rows);
}

Segmentation segmentTrunk(const cv::Mat& bgr, const SegmentationParams& p, const CancelToken& cancel) {
  Segmentation seg;
  segmentBank(seg, bgr, p.bank, cancel);
  segmentValleys(seg, p.valley);
  segmentNms(seg, p.nms);
  segmentBright(seg, bgr, p.bright);
  segmentMad(seg, bgr, p.mad);
  segmentSky(seg, bgr, p.sky);
  segmentContinuity(seg, p.continuity);
  return seg;
}

}  // namespace orchard::stereo
