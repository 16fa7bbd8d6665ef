#pragma once
// Data passed between the stages of the trunk pipeline (Durand-Petiteville et
// al., RA-L 2018). Everything here is a plain value; the Frame in
// trunk_pipeline.h owns one of each.
#include <Eigen/Geometry>
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <vector>

namespace orchard::trunks {

// Ground plane n.p + d = 0 in the input cloud's coordinates, with n pointing up
// (towards the sensor side) so d is the sensor's height above the plane.
struct GroundPlane {
  Eigen::Vector3f normal{0, 0, 1};
  float d = 0;
  int sampleInliers = 0;  // inliers among XYZ_S after the refit (estimated from the refit subset)
  int iterations = 0;
  float rms = 0;           // RMS distance of the inliers, m
};

// Geometry of one polar image. Columns are bearing, with the largest bearing
// (the sensor's left) in column 0, as the sensor sees the scene; rows are range,
// far range at the top (row 0) and the sensor at the bottom, so a trunk's shadow
// is a vertical empty band whose bottom is the trunk.
struct PolarGeometry {
  double mu = 0.5;          // m per row
  double thetaDeg = 1.0;    // degrees per column
  double bearingMaxDeg = 0; // left edge of column 0
  int rows = 0;
  int cols = 0;

  int rowOfRange(double r) const { return rows - 1 - static_cast<int>(r / mu); }
  int colOfBearing(double bearingDeg) const {
    return static_cast<int>((bearingMaxDeg - bearingDeg) / thetaDeg);
  }
  // Range of the near (lower) edge of a row and of its centre.
  double rangeNearEdge(int row) const { return (rows - 1 - row) * mu; }
  double rangeCentre(double row) const { return (rows - 0.5 - row) * mu; }
  double bearingCentreDeg(double col) const { return bearingMaxDeg - (col + 0.5) * thetaDeg; }
};

struct PolarImage {
  PolarGeometry geometry;
  cv::Mat counts;    // CV_16U: ground points per pixel (saturating)
  cv::Mat occupied;  // CV_8U 0/1: shape pixels after hole filling (what coins see)
  int filledPixels = 0;  // empty pixels turned into shape by hole filling
};

// The paper's Fig. 5 events; the GUI draws each in its colour.
enum class CoinEvent : std::uint8_t { Start, Drop, Entrance, Explore, Ejected, Stuck };
const char* coinEventName(CoinEvent e);

// The paper's Fig. 5 / Fig. 7 colour code, shared by every drawing of coins
// and candidates (the CLI's pictures and the GUI's polar view).
struct Rgb {
  std::uint8_t r, g, b;
};
Rgb coinEventColour(CoinEvent e);  // start green, drop white, entrance purple,
                                   // explore cyan, ejected orange, stuck red
constexpr Rgb kCoarseCandidateColour{230, 230, 0};  // candidates of I_1: yellow
constexpr Rgb kAcceptedColour{0, 200, 0};           // selected: green
constexpr Rgb kRejectedColour{230, 0, 0};           // rejected: red

struct CoinStep {
  std::int16_t row = 0;
  std::int16_t col = 0;
  CoinEvent event = CoinEvent::Start;
};

struct CoinTrajectory {
  std::vector<CoinStep> steps;  // first is Start, last is Ejected or Stuck
  bool stuck() const { return !steps.empty() && steps.back().event == CoinEvent::Stuck; }
};

struct ConcavityLevel {
  std::vector<CoinTrajectory> coins;
  std::vector<CoinStep> finals;  // positions of the stuck coins (C_E of this image)
};

struct TrunkDetection {
  double x = 0, y = 0;    // ground frame, m (trunk centre or shadow edge, see params)
  double range = 0;       // m
  double bearingDeg = 0;  // degrees, positive to the left
  double diameter = 0;    // estimated from the shadow's width, m
  double rawScore = 0;    // S_O: points of XYZ_S in the K_O x K_O square
  double score = 0;       // S_O after range compensation, compared with T_O
  bool accepted = false;
  int row = 0, col = 0;   // pixel of the concavity bottom in I_N
  int coins = 0;          // stuck coins merged into this detection
  int trunkPoints = 0;    // trunk-zone points that located it (0: none, or paper mode)
  // What stands above the trunk zone over the trunk (trunk_rise), as a share
  // of the trunk's own zone points; -1: not asked (paper mode, trunk_rise 0,
  // or that band above what the view sees there).
  float riseShare = -1;
  // The tests of stage 6 it failed, a Rejection bit each (0: accepted), so
  // that a user tuning a threshold sees which one turned a trunk down.
  std::uint8_t rejectedBy = 0;
};

// Stage 6's tests, as bits of TrunkDetection::rejectedBy; rejection.h names
// them for the results file and the views.
enum Rejection : std::uint8_t {
  kRejectedScore = 1,         // S_O at or below T_O (t_o)
  kRejectedNoTrunk = 2,       // no trunk-zone cluster in its shadow
  kRejectedThin = 4,          // diameter below min_diameter
  kRejectedThick = 8,         // diameter above max_diameter
  kRejectedNothingAbove = 16  // trunk_rise: too little stands over the trunk zone
};

}  // namespace orchard::trunks
