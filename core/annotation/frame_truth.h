#pragma once
// Ground truth of one frame, for every pipeline: the "sidecar" stored next to
// the frame ("scene.pcd" -> "scene.truth.json"). Documented JSON, schema 2:
//   {"schema_version": 2, "kind": "orchardlab-frame-truth",
//    "frame": "scene.pcd",                  file name of the frame, relative to the sidecar
//    "source": "...",                       what produced it (generator and seed, annotator...)
//    "exhaustive": true,                    false: only some objects are labelled
//    ... each pipeline's objects under its own key, read and written by the
//        pipeline (PipelineInterface::readTruth/writeTruth), in registry order:
//        trunks/trunk_truth_json.h  [{"x", "y", "diameter", "visible"}], ground frame, m
//        apples/apple_truth_json.h  [{"id", "kind", "centre": [x, y, z], "centre_known",
//                 "diameter", "visibility": "full"|"partial"|"unknown", "box": [u0, v0, u1, v1]}]
//        stereo/stereo_truth_json.h {"left_mask": "x.left-mask.png", "right_mask", "left_disparity",
//                 "right_disparity"}: trunk masks as PNGs beside the sidecar
//        convex/convex_truth_json.h "convex_fruit": [{"box": [u0, v0, u1, v1], "kind",
//                 "category": "C1"|"C2"|"C3"|null}]: fruit categorised by a person
//    "rejected": [{"object": "trunk"|"apple", "position": [x, y, z]}]}
// Trunks live in the ground frame of the trunk pipeline (origin on the ground
// below the sensor, x along the heading, y left, z up); apples in the camera
// frame (x right, y down, z forward). "visible": false marks trunks that exist
// but the sensor cannot see: evaluation neither asks for them (no miss) nor
// punishes detecting them (no false positive). "rejected" records detections a
// reviewer marked as false positives, so a review survives re-runs.
//
// Schema 1 files (trunks only, "frame": "ground") still load. A file from a
// newer schema, or one that does not parse, is refused with an IoError naming
// the file and the problem -- and never overwritten by the loader.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "annotation/apple_truth.h"
#include "annotation/convex_truth.h"
#include "annotation/stereo_truth.h"

namespace orchard {

struct TrunkTruth {
  double x = 0;
  double y = 0;
  double diameter = 0;
  bool visible = true;
};

// A detection a reviewer rejected ("mark as false positive").
struct RejectedDetection {
  std::string object;  // "trunk" or "apple"
  Eigen::Vector3d position{0, 0, 0};
};

struct FrameTruth {
  std::string frame;   // the frame's file name (relative to the sidecar), may be empty
  std::string source;  // what produced it
  std::vector<TrunkTruth> trunks;
  AppleTruthList apples;
  StereoMaskTruth stereo;
  FruitMarkList convexFruit;
  std::vector<RejectedDetection> rejected;
  // false: only some objects are labelled (the GRAP recordings label 26 of
  // a tree's apples), so an unmatched detection is "unlabelled", not false.
  bool exhaustive = true;
  bool operator==(const FrameTruth& other) const;
};

constexpr int kFrameTruthSchemaVersion = 2;

FrameTruth loadFrameTruth(const std::string& path);  // throws IoError
// Atomic (temporary file + rename): an interrupted save leaves the old file.
// Refuses (IoError) values that would not load back (NaN, negative diameter).
void saveFrameTruth(const FrameTruth& truth, const std::string& path);
// Removes a sidecar (an autosave, once committed) and the files the
// pipelines wrote beside it under names derived from its own (the stereo
// masks' PNGs); files a truth names itself stay. Missing files are fine.
void removeFrameTruth(const std::string& path);
FrameTruth frameTruthFromJson(const std::string& text, const std::string& origin);
std::string frameTruthToJson(const FrameTruth& truth, const std::string& origin);

// One row per object: object,x,y,z,diameter,visible,visibility,id,kind,u0,v0,u1,v1
// (trunks: z empty, ground frame; apples: camera frame; rejected detections as
// object "rejected-trunk"/"rejected-apple"). For spreadsheets; the sidecar
// stays the format that loads back.
std::string frameTruthCsv(const FrameTruth& truth);

// For the pipelines' parts of the sidecar (PipelineInterface::writeTruth):
// IoError naming `origin` and `where` unless ok; a vector as a JSON array.
void requireSavable(bool ok, const std::string& where, const std::string& origin);
// Sidecars carry what an annotation can mean, not floating-point noise
// (0.21, not 0.21000000000000002): positions to the millimetre, diameters
// to 0.1 mm, image coordinates to 0.1 px. A value rounded here is the
// double nearest to its decimal text, which the JSON writer prints as that
// text and the reader reads back exactly: load(save(t)) == sidecarForm(t),
// and saving it again gives the same bytes.
inline constexpr int kMetreDecimals = 3;
inline constexpr int kDiameterDecimals = 4;
inline constexpr int kPixelDecimals = 1;
double roundedForJson(double value, int decimals);
void roundVector3(Eigen::Vector3d& v, int decimals);
// The truth as its sidecar keeps it: every pipeline's roundTruth applied.
FrameTruth sidecarForm(FrameTruth truth);
nlohmann::ordered_json jsonVector3(const Eigen::Vector3d& v);
// The text of a visibility ("full", "partial", "unknown") and back (nullopt
// for other text).
const char* visibilityText(AppleVisibility v);
std::optional<AppleVisibility> visibilityFromText(const std::string& text);

// "dir/scene.pcd" -> "dir/scene.truth.json"
std::string sidecarPathFor(const std::string& framePath);

}  // namespace orchard
