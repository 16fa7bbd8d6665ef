#pragma once
// A tree map from a terrestrial laser scan of a plot, by the forestry
// inventory method (TreeLS's tree map, the DBH slice of every inventory):
// heights normalised to the local ground, the slice at breast height
// (1.0-1.6 m) kept, its points clustered into stem sections and a circle
// fitted to each. The result is the scan's ground truth in the scan's own
// x, y -- what "view it as a sensor" carries into each view.
//
// Not the trunk pipeline: that sees a scene from one sensor through its
// shadows; this reads the whole plot, stems scanned from every side.
#include <cstdint>
#include <string>
#include <vector>

#include "annotation/frame_truth.h"
#include "framework/cloud.h"

namespace orchard::forestry {

struct StemMapOptions {
  double groundCell = 1.0;                 // m: ground grid
  double sliceLow = 1.0, sliceHigh = 1.6;  // m above the ground
  double clusterGap = 0.1;                 // m: slice points this close join one section
  int minPoints = 30;                      // per stem section
  double minDiameter = 0.05, maxDiameter = 1.2;  // m
  double circleBand = 0.02;                // m: a point this near the circle is on the bark
  double minInlierShare = 0.5;             // of the section's points on the circle
  int minArcOctants = 3;                   // of 8 around the centre holding inliers (one side scanned at least)
  std::uint64_t seed = 1;                  // the circle fit's RANSAC
};

struct Stem {
  double x = 0, y = 0;   // centre, the scan's coordinates
  double diameter = 0;   // m, at breast height
  double z = 0;          // ground height under it
  int points = 0;        // slice points of the section
  double rms = 0;        // m: inliers' distance to the circle
  int octants = 0;       // of 8 around the centre with inliers
};

struct StemMap {
  std::vector<Stem> stems;
  int sections = 0;          // clusters in the slice with enough points
  int rejected = 0;          // sections no circle fitted (branches, shrubs, fences)
  std::size_t slicePoints = 0;
};

// Deterministic for a given seed. Throws orchard::Error on a cloud with
// fewer than 100 finite points or options out of range.
StemMap mapStems(const PointCloud& scan, const StemMapOptions& options = {});

// The map as ground truth (trunks in the scan's x, y, all visible), with its
// provenance in `source`.
FrameTruth stemMapTruth(const StemMap& map, const std::string& scanName, const StemMapOptions& options = {});

}  // namespace orchard::forestry
