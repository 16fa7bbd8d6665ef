#pragma once
// Stage 4: N polar images of XYZ_P at increasing resolution (K_I).
#include <vector>

#include "framework/cancel.h"
#include "framework/param_bindings.h"
#include "framework/params.h"
#include "trunks/ground_extract.h"
#include "trunks/sampling_density.h"
#include "trunks/trunk_types.h"

namespace orchard::trunks {

struct PolarParams {
  double maxRange = 20;  // m
  int levels = 2;        // N
  double muCoarse = 0.5, thetaCoarse = 1.0;  // (mu_1, theta_1): m, deg
  double muFine = 0.05, thetaFine = 0.1;     // (mu_N, theta_N): m, deg
  // Hole tolerance (see fillHoles): radial gaps up to holeAngle * r^2 / h are
  // filled, lateral gaps up to lateralFillDeg. Both 0 = the paper's images.
  double holeAngle = 0.003;     // rad
  double lateralFillDeg = 0.15; // deg
  bool fovWall = true;          // outside the sensor's field of view is shape, not shadow
  bool sensorReach = true;      // the images end where the cloud's ground ends, if before maxRange
  static const ParamBindings<PolarParams>& bindings();  // its parameters, each key once
  static const ParamSpecList& specs() { return bindings().specs(); }
};

// Where the ground points end, rounded up to mu_1 (at most maxRange): the far
// edge of the farthest mu_1 band holding at least 1 in 10,000 of them (and 3).
// A sensor's range limit cuts the ground sharply (the D435's 10 m, the Azure
// Kinect's 5.46 m); beyond it nothing was measured, and images reaching on
// to maxRange showed that band as one empty area open to every shadow near
// the limit, so coins entered it at the top and wandered. Ending the images
// there drops the coins at the limit, into the shadows that reach it. Counts
// per band: the same whatever the points' order.
double groundReach(const PolarPoints& ground, double maxRange, double muCoarse);

// Resolution of level i (0-based) of n: geometric steps from coarse to fine.
// The paper uses N = 2, so only (mu_1, theta_1) and (mu_N, theta_N) are given.
void levelResolution(const PolarParams& p, int i, double& mu, double& thetaDeg);

// sensorHeight is the sensor's height above the plane (stage 2), which sets how
// fast the ground sampling thins out with range.
// fov: the sensor's field of view on the ground when known (organized clouds).
std::vector<PolarImage> buildPolarImages(const PolarPoints& ground, double sensorHeight,
                                         const PolarParams& p, const CancelToken& cancel = {},
                                         const FieldOfView* fov = nullptr,
                                         const SamplingDensity* sampling = nullptr);

// Hole tolerance, our addition to the paper (its images come from a denser,
// nearer-looking rig). A camera at height h samples the ground at radial steps
// of about r^2 * dphi / h (dphi: angle between pixel rows), so beyond a few
// metres a 5 cm polar image has whole empty rows, which eject every coin.
// Filling, per column, empty runs that are enclosed by shape above and below and
// shorter than holeAngle * r^2 / h restores the shape without moving a shadow's
// bottom: a shadow is open towards far range, so it is never enclosed and short.
// Then empty runs across bearing of at most lateralFillDeg are filled (stereo
// dropouts). Returns the number of pixels filled.
// When the cloud's sampling is known, each tolerance is at least what that
// sampling leaves between neighbouring ground points at the row's range (a
// gap of up to kSpacingsFilled input spacings is sampling, not a shadow; on
// the reference camera that is the parameters' own value, so they decide).
int fillHoles(cv::Mat& occupied, const PolarGeometry& g, double sensorHeight, const PolarParams& p,
              const SamplingDensity* sampling = nullptr);
inline constexpr double kSpacingsFilled = 2.0;

// The polar image spans the bearings of all ground seen, but at a given range
// the sensor sees a narrower fan; the pixels outside it are empty for want of
// a view, not because something casts a shadow. Left empty, they join any
// trunk's shadow near the side of the view to the image border, and coins
// exploring it are ejected (a trunk 3 m away at 35 deg in a 90 deg view is lost
// that way). When the view is known (organized clouds: the rays of the image's
// side columns) pixels outside it become shape, at every range. Otherwise the
// view at a row is estimated as the span between the outermost shape pixels
// within +-1 m of range (the fan's edge moves smoothly with range, holes do
// not), and rows with no shape near them are left alone. Returns the number of
// pixels set.
int wallOffFieldOfView(cv::Mat& occupied, const PolarGeometry& g, const FieldOfView* fov = nullptr);

}  // namespace orchard::trunks
