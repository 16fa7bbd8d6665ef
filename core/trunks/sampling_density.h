#pragma once
// How finely the cloud samples the scene, measured from its points: the
// angular spacing of XYZ_S as seen from the sensor, by range. Our addition to
// the paper, so that the pipeline holds on clouds that are not a camera's
// image: the same scene written without its grid, voxel-downsampled, cropped,
// or from a sensor with another angular pitch. Stages 4 and 6 scale what
// depends on point spacing by it:
//   - the polar images' hole tolerances grow to a couple of input spacings
//     (a 2 cm voxel grid leaves 0.6 deg between ground points at 2 m, six
//     fine-image columns that a camera's 0.07 deg pitch never leaves);
//   - the density map M_D and the trunk clusters count each point as the
//     number of points a camera of the reference pitch would have put there
//     (weight = (spacing / reference spacing)^2), so T_O and the cluster sizes
//     keep their meaning whatever sampled the scene.
//
// The estimator: a random subset of the above-ground points of XYZ_S (at
// most 8,000 and at most a quarter, chosen by their draws (point_draw.h), so
// that whatever grid the sensor or a filter left is thinned into a random
// pattern, and the same points are chosen whatever the cloud's order); for
// each, the nearest neighbour in (bearing, elevation) seen from the sensor.
// Per 1 m of range the view's solid angle per point is pi * mean(d^2) (a
// Poisson process's; the mean, not the median, because surfaces seen
// obliquely crowd their points, and the top 5 % trimmed: flying pixels),
// scaled back by the subset fraction. Angles, not metres: a camera's angular
// pitch does not change with range or depth noise, a voxel grid's is about
// leaf / range. The bins are then fitted with that model, spacing(r) =
// max(camera pitch, leaf / r), by a weighted L1 fit in log spacing: a pinhole's
// pitch itself varies across its image (by cos^2 of the angle off axis, 2x
// over a 90 deg view) and missing pixels (dropout rising with range) thin it
// out, so single bins scatter by +-25 % on a camera; the fit keeps what is the
// sensor's and what a voxel filter did, and nothing else.
//
// Known limit: within about 4 m a 2-3 cm voxel grid's weights come out low
// (tall grass keeps many voxels per direction, trunks few, and the estimator
// follows the grass). Trunks that near score many times T_O; the tests hold
// the counts at 4-10 m.
#include <vector>

#include "trunks/ground_extract.h"

namespace orchard::trunks {

struct SamplingDensity {
  // As measured: bin centres (m, ascending) and XYZ_S's angular spacing there
  // (deg, 1 / sqrt(points per deg^2)).
  std::vector<float> range, measuredDeg;
  // The fitted model for XYZ_S: max(cameraDeg, leafDegM / r).
  double cameraDeg = 0, leafDegM = 0;
  double sampleFraction = 1;     // |XYZ_S| / finite points of the input
  bool known() const { return cameraDeg > 0; }
  // XYZ_S's spacing at a range, interpolated (the nearest bin's beyond the ends).
  double sampleSpacingDeg(double r) const;
  // The input cloud's (before random sampling) spacing at a range.
  double inputSpacingDeg(double r) const;
  // What one point of XYZ_S at range r counts for, in points of the reference
  // sensor (weight 1 when the spacing is unknown).
  float weight(double r) const;
};

// XYZ_S's spacing as this estimator measures it on the synthetic ZED orchards
// (1280 x 720, 90 deg, sampled to 350,000 points), on which T_O and the
// cluster sizes were set: 0.111-0.113 deg (seeds 7201-7202; a test measures it).
constexpr double kReferenceSampleSpacingDeg = 0.112;

// sensorHeight: above the plane (the sensor sits at the ground frame's
// (0, 0, sensorHeight)); points at or below minHeight (the ground) are left
// out: the ground is seen at a grazing angle, so its angular density is not
// that of the trunks. Deterministic (a hash-chosen subset, no random numbers).
// draws: the sample's draws (point_draw.h), which choose the subset; without
// them, a hash of each point's ground-frame position to 1 mm does.
SamplingDensity measureSamplingDensity(const ExtractedGround& ground, double sensorHeight, double minHeight,
                                       double sampleFraction, const std::vector<std::uint32_t>* draws = nullptr);

}  // namespace orchard::trunks
