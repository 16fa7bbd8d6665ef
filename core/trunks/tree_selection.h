#pragma once
// Stage 6: tree selection. Stuck coins in one concavity bottom become one
// candidate; a candidate is a tree if its occupancy score S_O (points of XYZ_S
// in the K_O x K_O square of the density map M_D around it) exceeds T_O.
#include <vector>

#include "framework/cancel.h"
#include "framework/params.h"
#include "trunks/ground_extract.h"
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
  double tP = 0.25;              // from stage 3: what "above ground" means
  static ParamSpecList specs();
};

struct Selection {
  cv::Mat density;  // CV_32F, M_D at I_N's geometry
  std::vector<TrunkDetection> detections;  // accepted and rejected, nearest first
};

Selection selectTrees(const std::vector<CoinStep>& finals, const PolarImage& finest,
                      const ExtractedGround& ground, const SelectionParams& p,
                      const CancelToken& cancel = {});

}  // namespace orchard::trunks
