#pragma once
// Disparity and mask scores: ISCC 2019 Tables II-IV, Middlebury's bad-pixel
// rate and KITTI's D1. Disparity maps are CV_32F; NaN (or <= 0 where said) is
// "no disparity". Masks are CV_8U, non-zero = in.
#include <opencv2/core.hpp>

namespace orchard::stereo {

// Table II: pixel classes of a predicted mask against the truth mask.
struct MaskConfusion {
  long long tp = 0, fp = 0, tn = 0, fn = 0;
  double tpr() const;  // TP / (TP + FN); NaN when no positive
  double tnr() const;  // TN / (TN + FP)
  double acc() const;  // (TP + TN) / N
  double precision() const;  // TP / (TP + FP)
  double npv() const;        // TN / (TN + FN)
  // The standard rates. The paper's Table II prints them swapped: its "FPR"
  // column is 1 - TPR (the standard FNR) and its "FNR" is 1 - TNR.
  double fpr() const;  // FP / (FP + TN)
  double fnr() const;  // FN / (FN + TP)
};
MaskConfusion maskConfusion(const cv::Mat& predicted, const cv::Mat& truth);

// Table IV's overlap o(A, B) = n(A & B)^2 / (n(A) n(B)) with D and T read as
// label maps (the reading that reproduces the paper's figures from its
// Table II): tree = {D > 0} vs {T > 0}, non-tree = {D = 0} vs {T = 0}, all =
// pixels whose label agrees over N, squared (= ACC^2).
struct Overlap {
  double tree = 0, nonTree = 0, all = 0;
};
Overlap labelOverlap(const cv::Mat& predictedMask, const cv::Mat& truthMask);

// Table III (Eq. 12): 100/N * #{|D - T| > delta} over ALL pixels, D and T
// read as 0 where they give none (NaN or 0), as the paper's maps are
// trunk-only.
double badPixelPercentAll(const cv::Mat& disparity, const cv::Mat& truth, double delta);
// The same restricted to the pixels where T > 0 (the trunk); NaN when none.
double badPixelPercentOnTruth(const cv::Mat& disparity, const cv::Mat& truth, double delta);
// |median of D over pixels with T > 0 and D valid| - median(T > 0); NaN when
// either is empty. Signed: D's median minus T's.
double medianDisparityError(const cv::Mat& disparity, const cv::Mat& truth);

// Middlebury's bad-pixel rate, %: over pixels with valid truth (T > 0) inside
// `region` (empty: all of them), |D - T| > delta; a hole (NaN) is bad.
// density = fraction of those pixels where D is valid.
struct BadPixels {
  double percent = 0;
  double density = 0;
  long long pixels = 0;
};
BadPixels middleburyBadPixels(const cv::Mat& disparity, const cv::Mat& truth, double delta,
                              const cv::Mat& region = cv::Mat());
// KITTI's D1: a pixel with valid truth is bad when |D - T| > 3 px AND
// > 5 % of T; holes are bad. Over `region` (empty: all valid truth).
BadPixels kittiD1(const cv::Mat& disparity, const cv::Mat& truth, const cv::Mat& region = cv::Mat());

}  // namespace orchard::stereo
