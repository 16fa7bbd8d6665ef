#include "apples/apple_inputs.h"

#include <filesystem>

#include "annotation/frame_truth.h"
#include "apples/grap_truth.h"
#include "framework/errors.h"
#include "io/bag/bag_frames.h"
#include "io/cloud_io.h"
#include "rgbd/rgbd_io.h"

namespace orchard::apples {

AppleBatchInput loadAppleInput(const AppleInputFiles& in, std::vector<std::string>* files) {
  namespace fs = std::filesystem;
  auto note = [&](const std::string& f) {
    if (files && !f.empty()) files->push_back(f);
  };
  if (!bag::isBagFrameRef(in.frame) && !fs::is_regular_file(in.frame)) throw IoError(in.frame, "frame not found");
  AppleBatchInput out;
  out.name = in.frame;
  const RgbdPaths found = findRgbdCompanions(in.frame);
  const std::string depth = !in.depth.empty() ? in.depth : found.depth;
  const std::string intrinsics = !in.intrinsics.empty() ? in.intrinsics : found.intrinsics;
  if (isImagePath(in.frame)) {
    const RgbdPaths p = requireRgbdCompanions(in.frame, depth, intrinsics);
    out.frame.rgbd = std::make_shared<RgbdFrame>(readRgbdFrame(in.frame, p.depth, p.intrinsics));
    note(in.frame), note(p.depth), note(p.intrinsics);
  } else if (!depth.empty() && !intrinsics.empty()) {
    out.frame.rgbd = std::make_shared<RgbdFrame>(readRgbdFrame(in.frame, depth, intrinsics));
    note(in.frame), note(depth), note(intrinsics);
  } else {
    if (!in.depth.empty() || !in.intrinsics.empty())
      throw IoError(in.frame, "a cloud frame takes --depth and --intrinsics together (or neither)");
    auto cloud = std::make_shared<PointCloud>(loadCloud(in.frame));
    if (!cloud->hasColor()) throw IoError(in.frame, "the apple pipeline needs a coloured cloud (no rgb)");
    out.frame.cloud = std::move(cloud);
    note(in.frame);
  }

  if (!in.truth.empty()) {
    const FrameTruth t = loadFrameTruth(in.truth);
    out.truth = t.apples;
    out.truthExhaustive = t.exhaustive;
    note(in.truth);
    return out;
  }
  if (!in.findTruth) return out;
  const std::string sidecar = sidecarPathFor(in.frame);
  if (fs::is_regular_file(sidecar)) {
    const FrameTruth t = loadFrameTruth(sidecar);
    out.truth = t.apples;
    out.truthExhaustive = t.exhaustive;
    note(sidecar);
    return out;
  }
  const GrapTruthFiles grap = findGrapTruthFiles(in.frame);
  if (grap.complete()) {
    out.truth = loadGrapTruth(grap, out.frame.rgbd.get());
    out.truthExhaustive = false;
    note(grap.annotations), note(grap.labelmap), note(grap.mask);
    for (const auto& m : grap.measures) note(m);
  }
  return out;
}

}  // namespace orchard::apples
