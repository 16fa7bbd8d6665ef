#pragma once
// Which files make a stereo frame: the naming rules (documented in the README,
// "Stereo pairs"). A frame is named by its first (left, reference) image; its
// partner, calibration and ground truth are found beside it:
//
//  layout        first image                 partner                calibration        truth
//  ISCC 2019     X_ref.png                   X_tar.png              -                  X_ref_r_b.png (mask), X_ref_r.png
//                                                                                      (cut-out), disparity_maps/X_ref_d.png
//                                                                                      (8-bit), and the same for X_tar
//  left/right    ...left...                  ...right...            calib.* beside     ...left..._mask.png, disp_left.*
//  Middlebury 03 im2.png / X_image_02.png    im6.png / X_image_06   -                  disp2.png / X_disp_02.png (/ 4),
//                                                                                      nonocc.png or *occlusion_left.png
//  Middlebury 14 im0.png                     im1.png                calib.txt          disp0GT.pfm or disp0.pfm,
//                                                                                      mask0nocc.png (255 = non-occluded)
//  KITTI         image_0|image_2/N_10.png    image_1|image_3/N_10   calib/N.txt or     disp_noc[_0]/N_10.png (noc),
//                                                                   calib_cam_to_cam/  disp_occ[_0]/N_10.png (all), / 256
//
// A stem that matches no rule is not a stereo frame.
#include <optional>
#include <string>

namespace orchard::stereo {

enum class StereoLayout { Iscc, LeftRight, Middlebury2003, Middlebury2014, Kitti };

struct StereoFiles {
  StereoLayout layout = StereoLayout::LeftRight;
  std::string left, right;  // left = the frame (reference)
  std::string calibration;  // empty: none found
  // Truth (each empty when absent). Disparity maps are of the left image
  // (leftDisparity) and of the right one (rightDisparity).
  std::string leftMask, rightMask;      // 255 = trunk
  std::string leftCutout, rightCutout;  // the trunk's pixels on black
  std::string leftDisparity, rightDisparity;
  double disparityScale8 = 1;           // divisor of an 8-bit disparity map
  std::string leftNonOccluded;          // mask: non-zero = not occluded
  std::string leftAllDisparity;         // KITTI disp_occ: every pixel with truth (leftDisparity = noc)
};

// The layout a path's name follows as a first image, or none (a partner, a
// truth file or an unrelated image).
std::optional<StereoLayout> firstImageLayout(const std::string& path);
// The partner of a first image by its layout's rule (without checking it exists).
std::string partnerOf(const std::string& first, StereoLayout layout);
// The frame's files: `right` and `calibration` as given, or (empty) by the
// rules; truth files only where they exist. IoError naming the file when the
// name follows no rule and no partner is given, or the partner is missing.
StereoFiles findStereoFiles(const std::string& first, const std::string& right = "",
                            const std::string& calibration = "");

}  // namespace orchard::stereo
