#pragma once
// Table I of ISCC 2019: how close the segmented image I_s is to the manual
// cut-out. The paper names the measures but not their variants; these are the
// variants used (see the spec's Table I notes), each stated where it is
// computed. All take 8-bit images of equal size (colour is converted to grey,
// BT.601) and return one number per image pair.
#include <opencv2/core.hpp>

namespace orchard::stereo {

// Wang et al. 2004: grey, Gaussian 11x11 window with sigma 1.5, K1 0.01,
// K2 0.03, L 255, the mean of the SSIM map over the positions where the
// window fits inside the image ("valid").
double ssim(const cv::Mat& a, const cv::Mat& b);

// Complex-wavelet SSIM (Sampat et al. 2009) in the pyssim flavour: a 1-D
// continuous wavelet transform of the flattened grey image with the Ricker
// wavelet at widths 1..30, K 0.01, the magnitude term times the phase term
// per pixel (each term's sums run over the widths), averaged over pixels.
double cwSsim(const cv::Mat& a, const cv::Mat& b, int widths = 30);

// Normalised cross-correlation on grey. centred = false: sum(AB) /
// sqrt(sum(A^2) sum(B^2)) (range 0..1, as the paper says); centred = true:
// the Pearson form. 0 when either image is constant zero.
double ncc(const cv::Mat& a, const cv::Mat& b, bool centred = false);

// 10 log10(255^2 / max(MSE, 1)) on grey: the MSE floor of 1 gives the paper's
// stated maximum of 48.13 dB.
double psnr(const cv::Mat& a, const cv::Mat& b);

}  // namespace orchard::stereo
