// Stereo evaluation: Table I image measures (against brute-force re-statements
// of their formulas), Table II-IV mask and disparity scores on hand-made maps
// whose counts are known, Middlebury/KITTI rates, and disparity file IO.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "framework/atomic_file.h"
#include "framework/errors.h"
#include "io/disparity_io.h"
#include "stereo/disparity_metrics.h"
#include "stereo/image_quality.h"
#include "test_temp.h"

using namespace orchard;
using namespace orchard::stereo;
namespace fs = std::filesystem;

namespace {

const float kNaN = std::numeric_limits<float>::quiet_NaN();

std::string tempPath(const std::string& name) {
  static const fs::path dir = orchard::testing::scratchDir("orchard_stereo");
  return (dir / name).string();
}

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// A textured 8-bit grey test image: smooth gradients plus a fixed pattern.
cv::Mat texture(int rows, int cols, unsigned seed = 1) {
  cv::Mat m(rows, cols, CV_8U);
  cv::RNG rng(seed);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x)
      m.at<uchar>(y, x) = cv::saturate_cast<uchar>(60 + 2 * x + y + 40 * std::sin(0.7 * x * y) + rng.uniform(0, 20));
  return m;
}

cv::Mat noisy(const cv::Mat& m, double sigma, unsigned seed = 7) {
  cv::Mat n(m.size(), CV_32F), out;
  cv::RNG(seed).fill(n, cv::RNG::NORMAL, 0, sigma);
  cv::Mat f;
  m.convertTo(f, CV_32F);
  cv::Mat(f + n).convertTo(out, CV_8U);
  return out;
}

// Wang et al.'s SSIM computed window by window, no filtering shortcut.
double bruteSsim(const cv::Mat& a, const cv::Mat& b) {
  const cv::Mat g1 = cv::getGaussianKernel(11, 1.5, CV_64F);
  const cv::Mat g = g1 * g1.t();
  const double c1 = 6.5025, c2 = 58.5225;
  double sum = 0;
  int n = 0;
  for (int y = 5; y + 5 < a.rows; ++y)
    for (int x = 5; x + 5 < a.cols; ++x) {
      double ma = 0, mb = 0, aa = 0, bb = 0, ab = 0;
      for (int i = -5; i <= 5; ++i)
        for (int j = -5; j <= 5; ++j) {
          const double w = g.at<double>(i + 5, j + 5), va = a.at<uchar>(y + i, x + j), vb = b.at<uchar>(y + i, x + j);
          ma += w * va, mb += w * vb, aa += w * va * va, bb += w * vb * vb, ab += w * va * vb;
        }
      const double sa = aa - ma * ma, sb = bb - mb * mb, sab = ab - ma * mb;
      sum += (2 * ma * mb + c1) * (2 * sab + c2) / ((ma * ma + mb * mb + c1) * (sa + sb + c2));
      ++n;
    }
  return sum / n;
}

// pyssim's cw_ssim_value restated literally: scipy.signal.cwt (direct
// "same" convolution with ricker(min(10 w, L), w)) of the flattened images.
double bruteCwSsim(const cv::Mat& a, const cv::Mat& b, int widths) {
  const int len = static_cast<int>(a.total());
  const auto cwt = [&](const cv::Mat& img, int w) {
    const int n = std::min(10 * w, len);
    std::vector<double> wav(n), out(len, 0.0);
    const double amp = 2 / (std::sqrt(3.0 * w) * std::pow(CV_PI, 0.25));
    for (int k = 0; k < n; ++k) {
      const double x = k - (n - 1) / 2.0;
      wav[k] = amp * (1 - x * x / (w * w)) * std::exp(-x * x / (2.0 * w * w));
    }
    const uchar* s = img.ptr<uchar>(0);
    for (int i = 0; i < len; ++i)
      for (int j = 0; j < len; ++j) {
        const int k = i + (n - 1) / 2 - j;  // full-convolution index of "same" output i
        if (k >= 0 && k < n) out[i] += s[j] * wav[k];
      }
    return out;
  };
  std::vector<double> mag(len, 0), sq(len, 0), cross(len, 0);
  for (int w = 1; w <= widths; ++w) {
    const std::vector<double> c1 = cwt(a, w), c2 = cwt(b, w);
    for (int i = 0; i < len; ++i) {
      mag[i] += std::fabs(c1[i]) * std::fabs(c2[i]);
      sq[i] += c1[i] * c1[i] + c2[i] * c2[i];
      cross[i] += c1[i] * c2[i];
    }
  }
  double sum = 0;
  for (int i = 0; i < len; ++i)
    sum += (2 * mag[i] + 0.01) / (sq[i] + 0.01) * (2 * std::fabs(cross[i]) + 0.01) / (2 * mag[i] + 0.01);
  return sum / len;
}

// 4x4 masks, counted by hand: TP 3, FP 2, FN 2, TN 9.
struct HandMasks {
  cv::Mat predicted = (cv::Mat_<uchar>(4, 4) << 255, 255, 255, 0,  //
                       255, 0, 0, 0,                                //
                       0, 0, 0, 0,                                  //
                       0, 0, 1, 0);
  cv::Mat truth = (cv::Mat_<uchar>(4, 4) << 255, 255, 0, 0,  //
                   0, 0, 0, 0,                               //
                   0, 0, 0, 0,                               //
                   200, 0, 7, 9);
};

}  // namespace

// --- Table II ----------------------------------------------------------------

TEST(StereoMetrics, MaskConfusionCountsHandMadeMasks) {
  const HandMasks m;
  const MaskConfusion c = maskConfusion(m.predicted, m.truth);
  EXPECT_EQ(c.tp, 3);
  EXPECT_EQ(c.fp, 2);
  EXPECT_EQ(c.fn, 2);
  EXPECT_EQ(c.tn, 9);
  EXPECT_DOUBLE_EQ(c.tpr(), 3.0 / 5);
  EXPECT_DOUBLE_EQ(c.tnr(), 9.0 / 11);
  EXPECT_DOUBLE_EQ(c.acc(), 12.0 / 16);
  EXPECT_DOUBLE_EQ(c.precision(), 3.0 / 5);
  EXPECT_DOUBLE_EQ(c.npv(), 9.0 / 11);
  EXPECT_DOUBLE_EQ(c.fpr(), 2.0 / 11);
  EXPECT_DOUBLE_EQ(c.fnr(), 2.0 / 5);
}

TEST(StereoMetrics, PaperFprIsOneMinusTprAndFnrIsOneMinusTnr) {
  const HandMasks m;
  const MaskConfusion c = maskConfusion(m.predicted, m.truth);
  // The paper's "FPR" column is 1 - TPR = our (standard) FNR, and its "FNR"
  // is 1 - TNR = our FPR; here the two differ, so a swap would show.
  EXPECT_DOUBLE_EQ(1.0 - c.tpr(), c.fnr());
  EXPECT_DOUBLE_EQ(1.0 - c.tnr(), c.fpr());
  EXPECT_NE(c.fpr(), c.fnr());
  // Table II, row 1: FPR_paper 0.2205 = 1 - TPR 0.7795.
  EXPECT_NEAR(1.0 - 0.7795, 0.2205, 1e-12);
}

TEST(StereoMetrics, ColourPredictionCountsAnyNonZeroChannel) {
  cv::Mat is(2, 2, CV_8UC3, cv::Scalar(0, 0, 0));
  is.at<cv::Vec3b>(0, 0) = {0, 0, 1};  // only red: still a segment pixel
  is.at<cv::Vec3b>(1, 1) = {5, 0, 0};
  const cv::Mat truth = (cv::Mat_<uchar>(2, 2) << 255, 0, 255, 0);
  const MaskConfusion c = maskConfusion(is, truth);
  EXPECT_EQ(c.tp, 1);
  EXPECT_EQ(c.fp, 1);
  EXPECT_EQ(c.fn, 1);
  EXPECT_EQ(c.tn, 1);
}

TEST(StereoMetrics, RatesAreNanWithoutPositives) {
  const cv::Mat zero = cv::Mat::zeros(3, 3, CV_8U);
  const MaskConfusion c = maskConfusion(zero, zero);
  EXPECT_TRUE(std::isnan(c.tpr()));
  EXPECT_DOUBLE_EQ(c.tnr(), 1.0);
  EXPECT_DOUBLE_EQ(c.acc(), 1.0);
}

// --- Table IV ----------------------------------------------------------------

TEST(StereoMetrics, OverlapFollowsTheSpecFormulas) {
  const HandMasks m;
  const Overlap o = labelOverlap(m.predicted, m.truth);
  const MaskConfusion c = maskConfusion(m.predicted, m.truth);
  EXPECT_DOUBLE_EQ(o.tree, 9.0 / 25);  // 3^2 / (5 * 5)
  EXPECT_NEAR(o.tree, c.tpr() * c.precision(), 1e-12);
  EXPECT_NEAR(o.nonTree, c.tnr() * c.npv(), 1e-12);
  EXPECT_DOUBLE_EQ(o.all, 0.75 * 0.75);
  EXPECT_NEAR(o.all, c.acc() * c.acc(), 1e-12);
}

TEST(StereoMetrics, OverlapReadsDisparityMapsAsLabels) {
  // D > 0 is "tree": a NaN hole and a 0 are both non-tree.
  const cv::Mat d = (cv::Mat_<float>(1, 4) << 12.5f, kNaN, 0.f, 3.f);
  const cv::Mat t = (cv::Mat_<float>(1, 4) << 12.f, 12.f, 0.f, 0.f);
  const Overlap o = labelOverlap(d, t);
  EXPECT_DOUBLE_EQ(o.tree, 1.0 / 4);     // 1^2 / (2 * 2)
  EXPECT_DOUBLE_EQ(o.nonTree, 1.0 / 4);  // {1, 2} vs {2, 3}
  EXPECT_DOUBLE_EQ(o.all, 0.25);         // agree on 2 of 4: 0.5^2
}

// --- Table III ---------------------------------------------------------------

TEST(StereoMetrics, BadPixelOverAllPixelsOfAZeroMapIsTheTrunkFraction) {
  cv::Mat t = cv::Mat::zeros(40, 50, CV_32F);
  t(cv::Rect(10, 5, 8, 25)).setTo(46.0f);  // 200 trunk pixels of 2000
  EXPECT_DOUBLE_EQ(badPixelPercentAll(cv::Mat::zeros(t.size(), CV_32F), t, 1.0), 10.0);
  // "No disparity" (NaN) reads as 0: the same score.
  EXPECT_DOUBLE_EQ(badPixelPercentAll(cv::Mat(t.size(), CV_32F, cv::Scalar(kNaN)), t, 1.0), 10.0);
  // Within delta everywhere: no bad pixel; 2 px off on the trunk: all trunk pixels bad.
  EXPECT_DOUBLE_EQ(badPixelPercentAll(t + 0.5, t, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(badPixelPercentAll(t + 1.5, t, 1.0), 100.0);
  cv::Mat off = t.clone();
  off(cv::Rect(10, 5, 8, 25)) += 2.0;
  EXPECT_DOUBLE_EQ(badPixelPercentAll(off, t, 1.0), 10.0);
  EXPECT_DOUBLE_EQ(badPixelPercentAll(t, t, 1.0), 0.0);
  // The paper's 8-bit maps as read from disk, 0 = none (NaN), give the same answer.
  cv::Mat tNone = t.clone();
  tNone.setTo(kNaN, t == 0);
  EXPECT_DOUBLE_EQ(badPixelPercentAll(off, tNone, 1.0), 10.0);
}

TEST(StereoMetrics, BadPixelOnTruthAndMedianError) {
  cv::Mat t = cv::Mat::zeros(10, 10, CV_32F);
  t(cv::Rect(0, 0, 5, 4)).setTo(20.0f);  // 20 trunk pixels
  cv::Mat d = t.clone();
  d(cv::Rect(0, 0, 5, 2)) += 3.0;  // 10 pixels 3 px off
  d.at<float>(0, 0) = kNaN;        // one of them a hole: read as 0, still bad
  d.at<float>(9, 9) = 7.0f;        // off the trunk: not counted
  EXPECT_DOUBLE_EQ(badPixelPercentOnTruth(d, t, 1.0), 100.0 * 10 / 20);
  // D on the trunk: 9 x 23 and 10 x 20 (the hole left out): median 20, as T's.
  EXPECT_DOUBLE_EQ(medianDisparityError(d, t), 0.0);
  d.at<float>(2, 0) += 3.0f;  // now 10 x 23 and 9 x 20: median 23, signed D - T
  EXPECT_DOUBLE_EQ(medianDisparityError(d, t), 3.0);
  EXPECT_TRUE(std::isnan(badPixelPercentOnTruth(d, cv::Mat::zeros(t.size(), CV_32F), 1.0)));
  EXPECT_TRUE(std::isnan(medianDisparityError(cv::Mat::zeros(t.size(), CV_32F), t)));
}

// --- Middlebury, KITTI -------------------------------------------------------

TEST(StereoMetrics, MiddleburyCountsHolesAsBadAndReportsDensity) {
  const cv::Mat t = (cv::Mat_<float>(1, 6) << 10, 10, 10, 10, 0, kNaN);  // 4 valid truth pixels
  const cv::Mat d = (cv::Mat_<float>(1, 6) << 10.9f, 12, kNaN, 10, 99, 99);
  const BadPixels b = middleburyBadPixels(d, t, 1.0);
  EXPECT_EQ(b.pixels, 4);
  EXPECT_DOUBLE_EQ(b.percent, 50.0);  // 12 (off by 2) and the hole
  EXPECT_DOUBLE_EQ(b.density, 0.75);
  // A region keeps only its pixels.
  const cv::Mat region = (cv::Mat_<uchar>(1, 6) << 255, 255, 0, 0, 255, 255);
  const BadPixels r = middleburyBadPixels(d, t, 1.0, region);
  EXPECT_EQ(r.pixels, 2);
  EXPECT_DOUBLE_EQ(r.percent, 50.0);
  EXPECT_DOUBLE_EQ(r.density, 1.0);
}

TEST(StereoMetrics, KittiD1NeedsThreePixelsAndFivePercent) {
  const cv::Mat t = (cv::Mat_<float>(1, 6) << 100, 100, 20, 20, 50, 50);
  // 4 px at T=100 is good (4 < 5 % of 100); 6 px is bad; 4 px at T=20 is bad
  // (> 3 and > 1); 2.9 px is good (< 3); a hole is bad; 3.5 px at T=50 is bad
  // (> 3 and > 2.5).
  const cv::Mat d = (cv::Mat_<float>(1, 6) << 104, 106, 24, 22.9f, kNaN, 53.5f);
  const BadPixels b = kittiD1(d, t);
  EXPECT_EQ(b.pixels, 6);
  EXPECT_DOUBLE_EQ(b.percent, 100.0 * 4 / 6);
  EXPECT_DOUBLE_EQ(b.density, 5.0 / 6);
  const cv::Mat good = (cv::Mat_<float>(1, 1) << 104);
  const cv::Mat truth = (cv::Mat_<float>(1, 1) << 100);
  EXPECT_DOUBLE_EQ(kittiD1(good, truth).percent, 0.0);
  EXPECT_DOUBLE_EQ(middleburyBadPixels(good, truth, 1.0).percent, 100.0);
}

// --- Table I -----------------------------------------------------------------

TEST(StereoMetrics, SsimIsOneOnItselfBelowOneWithNoiseAndSymmetric) {
  const cv::Mat a = texture(40, 50), b = noisy(a, 12);
  EXPECT_NEAR(ssim(a, a), 1.0, 1e-12);
  const double s = ssim(a, b);
  EXPECT_LT(s, 0.95);
  EXPECT_GT(s, 0.2);
  EXPECT_NEAR(ssim(b, a), s, 1e-12);
  EXPECT_LT(ssim(a, noisy(a, 30)), s);
}

TEST(StereoMetrics, SsimMatchesTheWindowByWindowDefinition) {
  const cv::Mat a = texture(24, 31, 3), b = noisy(a, 15);
  EXPECT_NEAR(ssim(a, b), bruteSsim(a, b), 1e-9);
  // Two constants: only the luminance term is left.
  const cv::Mat c100(20, 20, CV_8U, cv::Scalar(100)), c120(20, 20, CV_8U, cv::Scalar(120));
  EXPECT_NEAR(ssim(c100, c120), (2 * 100 * 120 + 6.5025) / (100 * 100 + 120 * 120 + 6.5025), 1e-9);
}

TEST(StereoMetrics, ColourIsComparedAsBt601Grey) {
  cv::Mat colour(30, 30, CV_8UC3);
  cv::randu(colour, 0, 255);
  cv::Mat grey;
  cv::cvtColor(colour, grey, cv::COLOR_BGR2GRAY);
  EXPECT_NEAR(ssim(colour, grey), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(psnr(colour, grey), 10 * std::log10(255.0 * 255.0));
}

TEST(StereoMetrics, NccNonCentredOfAnImageAndTwiceItselfIsOne) {
  const cv::Mat a = texture(20, 20) / 2, twice = a * 2;
  EXPECT_NEAR(ncc(a, twice), 1.0, 1e-12);
  EXPECT_NEAR(ncc(a, twice, true), 1.0, 1e-12);
  // An offset breaks the non-centred form but not Pearson's.
  const cv::Mat shifted = a + 60;
  EXPECT_LT(ncc(a, shifted), 0.999);
  EXPECT_NEAR(ncc(a, shifted, true), 1.0, 1e-12);
  // Negation: Pearson -1; the non-centred form of disjoint supports is 0.
  EXPECT_NEAR(ncc(a, 255 - a, true), -1.0, 1e-12);
  cv::Mat left = cv::Mat::zeros(10, 10, CV_8U), right = left.clone();
  left.colRange(0, 5).setTo(200);
  right.colRange(5, 10).setTo(90);
  EXPECT_DOUBLE_EQ(ncc(left, right), 0.0);
  EXPECT_DOUBLE_EQ(ncc(left, cv::Mat::zeros(10, 10, CV_8U)), 0.0);
}

TEST(StereoMetrics, PsnrClampsAtTheMseFloorAndMatchesAKnownMse) {
  const cv::Mat a = texture(20, 20) / 2;
  EXPECT_NEAR(psnr(a, a), 48.1308, 1e-4);
  EXPECT_NEAR(psnr(a, a + 10), 10 * std::log10(65025.0 / 100.0), 1e-9);  // MSE 100 = 28.13 dB
  cv::Mat few = a.clone();
  few.at<uchar>(0, 0) += 5;  // MSE 25 / 400 < 1: clamped
  EXPECT_NEAR(psnr(a, few), 48.1308, 1e-4);
}

TEST(StereoMetrics, CwSsimIsOneOnItselfAndDecreasesWithNoise) {
  const cv::Mat a = texture(30, 40);
  EXPECT_NEAR(cwSsim(a, a), 1.0, 1e-12);
  const double light = cwSsim(a, noisy(a, 5)), heavy = cwSsim(a, noisy(a, 25));
  EXPECT_LT(light, 1.0);
  EXPECT_LT(heavy, light);
  EXPECT_NEAR(cwSsim(noisy(a, 25), a), heavy, 1e-12);
}

TEST(StereoMetrics, CwSsimMatchesPyssimRestatedLiterally) {
  // 13 x 23 = 299 pixels: from width 30 on the wavelet is cut to the signal
  // length (299, odd), which moves scipy's "same" centre.
  const cv::Mat a = texture(13, 23, 5), b = noisy(a, 20, 9);
  EXPECT_NEAR(cwSsim(a, b, 32), bruteCwSsim(a, b, 32), 1e-9);
  EXPECT_NEAR(cwSsim(a, b, 4), bruteCwSsim(a, b, 4), 1e-9);
}

// --- Disparity IO ------------------------------------------------------------

TEST(DisparityIo, PfmRoundTripKeepsValuesAndNone) {
  cv::Mat d(5, 7, CV_32F);
  cv::randu(d, 0.0f, 300.0f);
  d.at<float>(0, 0) = kNaN;
  d.at<float>(4, 6) = kNaN;
  const std::string path = tempPath("round.pfm");
  writeDisparity(d, path);
  const cv::Mat back = readDisparity(path);
  ASSERT_EQ(back.type(), CV_32F);
  ASSERT_EQ(back.size(), d.size());
  for (int y = 0; y < d.rows; ++y)
    for (int x = 0; x < d.cols; ++x) {
      if (std::isnan(d.at<float>(y, x))) EXPECT_TRUE(std::isnan(back.at<float>(y, x)));
      else EXPECT_EQ(back.at<float>(y, x), d.at<float>(y, x));
    }
  // On disk: Middlebury's layout, the bottom row first, none as infinity.
  const std::string bytes = readFile(path);
  ASSERT_EQ(bytes.rfind("Pf\n7 5\n-1\n", 0), 0u);
  float first = 0, last = 0;
  std::memcpy(&first, bytes.data() + 10, 4);
  std::memcpy(&last, bytes.data() + bytes.size() - 4, 4);
  EXPECT_EQ(first, d.at<float>(4, 0));
  EXPECT_EQ(last, d.at<float>(0, 6));
  float none = 0;
  std::memcpy(&none, bytes.data() + 10 + 6 * 4, 4);  // d(4, 6), first file row
  EXPECT_TRUE(std::isinf(none));
}

TEST(DisparityIo, PfmReadsBigEndianAndInfinityAsNone) {
  // 2x1, scale +1 = big endian: 1.5 and +inf (0x3FC00000, 0x7F800000).
  const std::string bytes = std::string("Pf\n2\n1\n1.0\n") + std::string("\x3f\xc0\x00\x00\x7f\x80\x00\x00", 8);
  const std::string path = tempPath("big.pfm");
  writeBytes(path, bytes);
  const cv::Mat d = readPfm(path);
  ASSERT_EQ(d.size(), cv::Size(2, 1));
  EXPECT_EQ(d.at<float>(0, 0), 1.5f);
  EXPECT_TRUE(std::isnan(d.at<float>(0, 1)));
}

TEST(DisparityIo, TruncatedPfmThrowsNamingTheFile) {
  const std::string path = tempPath("truncated.pfm");
  writeBytes(path, std::string("Pf\n4 3\n-1\n") + std::string(20, '\0'));  // 48 bytes needed
  try {
    readPfm(path);
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  EXPECT_THROW(readDisparity(path), IoError);
}

TEST(DisparityIo, BadPfmHeadersThrowIoError) {
  const std::vector<std::string> bad = {"Pf\n", "Pf\nx 3\n-1\n", "Pf\n4 -3\n-1\n", "Pf\n4 3\n0\n",
                                        "Pf\n4 3\nabc\n", "Pg\n1 1\n-1\n1234"};
  for (std::size_t i = 0; i < bad.size(); ++i) {
    const std::string path = tempPath("bad" + std::to_string(i) + ".pfm");
    writeBytes(path, bad[i]);
    try {
      readPfm(path);
      ADD_FAILURE() << "no error for header " << i;
    } catch (const IoError& e) {
      EXPECT_EQ(e.path(), path);
    }
  }
  EXPECT_THROW(readPfm(tempPath("does-not-exist.pfm")), IoError);
}

TEST(DisparityIo, SixteenBitPngRoundTripAsKittiWritesIt) {
  const cv::Mat d = (cv::Mat_<float>(2, 3) << 0.5f, 89.25f, kNaN, 0.0f, 255.99609375f, 1.0f / 256);
  const std::string path = tempPath("kitti.png");
  writeDisparity(d, path);
  const cv::Mat raw = cv::imread(path, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(raw.type(), CV_16U);
  EXPECT_EQ(raw.at<uint16_t>(0, 1), 89 * 256 + 64);
  EXPECT_EQ(raw.at<uint16_t>(0, 2), 0);
  EXPECT_EQ(raw.at<uint16_t>(1, 1), 65535);
  const cv::Mat back = readDisparity(path);
  ASSERT_EQ(back.type(), CV_32F);
  EXPECT_EQ(back.at<float>(0, 0), 0.5f);
  EXPECT_EQ(back.at<float>(0, 1), 89.25f);
  EXPECT_TRUE(std::isnan(back.at<float>(0, 2)));
  EXPECT_TRUE(std::isnan(back.at<float>(1, 0)));  // 0 cannot be told from none
  EXPECT_EQ(back.at<float>(1, 1), 255.99609375f);
  EXPECT_EQ(back.at<float>(1, 2), 1.0f / 256);
  // Beyond 16 bits: refused, not clamped.
  EXPECT_THROW(writeDisparity(cv::Mat(1, 1, CV_32F, cv::Scalar(300)), tempPath("big.png")), IoError);
}

TEST(DisparityIo, EightBitPngAndFloatTiff) {
  const cv::Mat raw8 = (cv::Mat_<uchar>(1, 3) << 0, 4, 255);
  const std::string png = tempPath("mb2003.png");
  ASSERT_TRUE(cv::imwrite(png, raw8));
  const cv::Mat d = readDisparity(png, 4.0);  // Middlebury 2003: value / 4
  EXPECT_TRUE(std::isnan(d.at<float>(0, 0)));
  EXPECT_EQ(d.at<float>(0, 1), 1.0f);
  EXPECT_EQ(d.at<float>(0, 2), 63.75f);
  EXPECT_EQ(readDisparity(png).at<float>(0, 2), 255.0f);  // ISCC: scale 1

  const cv::Mat f = (cv::Mat_<float>(1, 3) << 0.0f, 12.5f, 61.25f);
  const std::string tif = tempPath("pandora.tif");
  ASSERT_TRUE(cv::imwrite(tif, f));
  const cv::Mat t = readDisparity(tif);
  EXPECT_TRUE(std::isnan(t.at<float>(0, 0)));
  EXPECT_EQ(t.at<float>(0, 1), 12.5f);
  EXPECT_EQ(t.at<float>(0, 2), 61.25f);

  cv::Mat colour(2, 2, CV_8UC3, cv::Scalar(1, 2, 3));
  const std::string colourPath = tempPath("colour.png");
  ASSERT_TRUE(cv::imwrite(colourPath, colour));
  EXPECT_THROW(readDisparity(colourPath), IoError);
}

TEST(DisparityIo, UnknownExtensionThrowsNamingFileAndFormats) {
  const cv::Mat d(2, 2, CV_32F, cv::Scalar(3));
  const std::string path = tempPath("map.jpg");
  try {
    writeDisparity(d, path);
    FAIL() << "no error";
  } catch (const IoError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(".pfm"), std::string::npos) << what;
    EXPECT_NE(what.find(".png"), std::string::npos) << what;
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_THROW(writeDisparity(d, tempPath("noextension")), IoError);
}
