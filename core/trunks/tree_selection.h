#pragma once
// Stage 6: tree selection. Stuck coins in one concavity bottom become one
// candidate; a candidate is a tree if its occupancy score S_O (points of XYZ_S
// in the K_O x K_O square of the density map M_D around it) exceeds T_O.
//
// With position = TrunkCentre (our default) a candidate is first moved from the
// concavity bottom to the trunk itself, found among the points of XYZ_S in the
// "trunk zone" (above tall grass, below the canopy) near the bottom, in the
// shadow's bearing band. The bottom alone is a biased estimate on real data:
// stereo noise scatters the trunk's base points behind it (the bottom moves
// back by about the noise), and tall grass at the foot of a trunk puts the
// bottom at the grass's front edge. The trunk's front surface is at the median
// range of those points, its centre (pi/4) * radius behind that (mean depth of
// a half cylinder), its diameter from their bearing spread. Candidates that end
// up on the same trunk are merged.
//
// A located trunk must also go on above the trunk zone (our addition): a
// tree's stem continues into its crown, so something (the stem, scaffold
// branches, leaves) stands within 0.5 m of it from 0.15 m above the zone to
// trunk_rise higher. Shrubs, regrowth and stumps that fill the zone end below
// it -- on the TreeLS pine plot they were every false positive within 5 m.
// Asked only where the view sees that band at the trunk's range (a camera
// pitched down may not see it near by).
#include <vector>

#include "framework/cancel.h"
#include "framework/param_bindings.h"
#include "framework/params.h"
#include "trunks/ground_extract.h"
#include "trunks/sampling_density.h"
#include "trunks/trunk_types.h"

namespace orchard::trunks {

enum class DensityPoints { All, AboveGround };
enum class TrunkPosition { ShadowEdge, TrunkCentre };

struct SelectionParams {
  int kO = 11;            // K_O, pixels of I_N
  double tO = 200;        // T_O
  DensityPoints density = DensityPoints::AboveGround;
  double rangeExponent = 1;      // S_O is scaled by (r / referenceRange)^exponent
  double referenceRange = 5;     // m
  double mergeDistance = 0.4;    // m: stuck coins this close are one candidate
  TrunkPosition position = TrunkPosition::TrunkCentre;
  double maxDiameter = 1.0;      // m: wider candidates are not trunks
  double minDiameter = 0.08;     // m: narrower candidates are not trunks
  double tP = 0.25;              // from stage 3: AboveGround counts points higher than this
  double trunkZoneLow = 0.55, trunkZoneHigh = 0.85;  // m: heights where a trunk is bare
  double refineWindow = 3;       // m: trunks searched up to this far behind the bottom
  double rise = 0.6;             // m: the band above the trunk zone that must hold something (0: off)
  static const ParamBindings<SelectionParams>& bindings();  // its parameters, each key once
  static const ParamSpecList& specs() { return bindings().specs(); }
};

struct Selection {
  cv::Mat density;  // CV_32F, M_D at I_N's geometry
  std::vector<TrunkDetection> detections;  // accepted and rejected, nearest first
};

// sampling: when known, every point of XYZ_S counts for its weight (the
// points the reference camera would have put there) in M_D and in the trunk
// clusters, and the clusters' bearing bins are at least a few of its spacings
// wide; unknown, a point counts 1 (the paper).
Selection selectTrees(const std::vector<CoinStep>& finals, const PolarImage& finest,
                      const ExtractedGround& ground, const SamplingDensity& sampling, const SelectionParams& p,
                      const CancelToken& cancel = {});

}  // namespace orchard::trunks
