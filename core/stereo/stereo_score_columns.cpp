#include "stereo/stereo_score_columns.h"

#include <cmath>

namespace orchard::stereo {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using S = StereoImageScore;
using B = Metric::Better;

double confusion(const S& s, double (MaskConfusion::*rate)() const) { return s.confusion ? ((*s.confusion).*rate)() : kNaN; }
double percentOf(const std::optional<BadPixels>& b) { return b ? b->percent : kNaN; }

}  // namespace

const std::vector<ScoreColumn>& stereoScoreColumns() {
  static const std::vector<ScoreColumn> columns{
      {"ssim", "SSIM", "I", [](const S& s) { return s.ssim; }, B::Higher, false, false},
      {"cwssim", "CW-SSIM", "I", [](const S& s) { return s.cwSsim; }, B::Higher, false, false},
      {"ncc", "NCC", "I", [](const S& s) { return s.ncc; }, B::Higher, false, false},
      {"psnr", "PSNR (dB)", "I", [](const S& s) { return s.psnr; }, B::Higher, false, true},
      {"tpr", "TPR", "II", [](const S& s) { return confusion(s, &MaskConfusion::tpr); }, B::Higher, true, false},
      {"tnr", "TNR", "II", [](const S& s) { return confusion(s, &MaskConfusion::tnr); }, B::Higher, true, false},
      // The paper's columns as it prints them: its "FPR" is 1 - TPR and its
      // "FNR" 1 - TNR (the standard FNR and FPR, swapped).
      {"fpr_paper", "FPR (paper: 1-TPR)", "II", [](const S& s) { return 1 - confusion(s, &MaskConfusion::tpr); },
       B::Lower, true, false},
      {"fnr_paper", "FNR (paper: 1-TNR)", "II", [](const S& s) { return 1 - confusion(s, &MaskConfusion::tnr); },
       B::Lower, true, false},
      {"fpr", "FPR", "II", [](const S& s) { return confusion(s, &MaskConfusion::fpr); }, B::Lower, true, false},
      {"fnr", "FNR", "II", [](const S& s) { return confusion(s, &MaskConfusion::fnr); }, B::Lower, true, false},
      {"acc", "ACC", "II", [](const S& s) { return confusion(s, &MaskConfusion::acc); }, B::Higher, true, false},
      {"bad_all", "Bad pixels % (all)", "III", [](const S& s) { return s.badAll; }, B::Lower, false, true},
      {"bad_trunk", "Bad pixels % (trunk)", "III", [](const S& s) { return s.badTrunk; }, B::Lower, false, true},
      {"median_error", "Median error (px)", "III", [](const S& s) { return s.medianError; }, B::Neither, false, true},
      {"abs_median_error", "|Median error| (px)", "III",
       [](const S& s) { return std::abs(s.medianError); }, B::Lower, false, true},
      {"overlap_tree", "Tree", "IV", [](const S& s) { return s.overlap ? s.overlap->tree : kNaN; }, B::Higher, false, false},
      {"overlap_nontree", "Non-Tree", "IV", [](const S& s) { return s.overlap ? s.overlap->nonTree : kNaN; }, B::Higher,
       false, false},
      {"overlap_all", "ALL", "IV", [](const S& s) { return s.overlap ? s.overlap->all : kNaN; }, B::Higher, false, false},
      {"bad1_nonocc", "bad 1 % nonocc", "full", [](const S& s) { return percentOf(s.bad1Nonocc); }, B::Lower, false, true},
      {"bad1_all", "bad 1 % all", "full", [](const S& s) { return percentOf(s.bad1All); }, B::Lower, false, true},
      {"bad2_nonocc", "bad 2 % nonocc", "full", [](const S& s) { return percentOf(s.bad2Nonocc); }, B::Lower, false, true},
      {"bad2_all", "bad 2 % all", "full", [](const S& s) { return percentOf(s.bad2All); }, B::Lower, false, true},
      {"density", "density", "full", [](const S& s) { return s.bad1All ? s.bad1All->density : kNaN; }, B::Higher, true,
       false},
      {"d1_nonocc", "D1 % nonocc", "full", [](const S& s) { return percentOf(s.d1Nonocc); }, B::Lower, false, true},
      {"d1_all", "D1 % all", "full", [](const S& s) { return percentOf(s.d1All); }, B::Lower, false, true},
  };
  return columns;
}

const std::vector<ScoreTable>& stereoScoreTables() {
  static const std::vector<ScoreTable> tables{
      {"I", "Table I: quality of I_s against the manual cut-out",
       "(grey BT.601; SSIM Gaussian 11x11 sigma 1.5 over valid windows; CW-SSIM pyssim flavour, Ricker widths 1-30; "
       "NCC non-centred; PSNR with MSE >= 1)"},
      {"II", "Table II: pixel classes of the trunk mask",
       "(the paper's FPR/FNR columns are 1-TPR and 1-TNR, its labels swapped; FPR and FNR are the standard rates)"},
      {"III", "Table III: disparity bad pixels (Eq. 12, delta 1)",
       "(all pixels: D and T are 0 off the trunk; trunk: only where T > 0; median error: median(D) - median(T) on the "
       "trunk)"},
      {"IV", "Table IV: overlap n(D&T)^2 / (n(D) n(T))", "(D and T as label maps: tree, non-tree, all = ACC^2)"},
      {"full", "Full-image disparity (Middlebury bad pixels, KITTI D1)",
       "(pixels with valid truth; holes count as bad; density = fraction with a disparity)"},
  };
  return tables;
}

}  // namespace orchard::stereo
