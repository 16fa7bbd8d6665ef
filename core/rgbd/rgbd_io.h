#pragma once
// Reading RGB-D frames: a colour image (or an organized coloured PCD whose rgb
// field is the colour image), a 16-bit depth image registered to it, and the
// colour camera's intrinsics; and turning a frame into an organized cloud.
//
// Intrinsics files, by extension:
//   .json        {"fx","fy","cx","cy","width","height","depth_unit_m"}; depth_unit_m
//                optional (default 0.001), every other key required
//   .yaml .yml   OpenCV FileStorage: camera_matrix or K (3x3), image_width and
//   (.xml with   image_height; depth_unit_m / depth_unit / depth_scale optional.
//   opencv_storage) A ROS camera_info YAML (camera_matrix: rows, cols, data) is
//                read the same way (framework/calibration_tree.h).
//   .xml         PCL grabber ("<rgb><focal_length_x>.. <principal_point_y>",
//                "<depth><z_multiplication_factor>"); width/height come from the images
// Every problem (missing key, non-positive focal length, principal point outside
// the image, image sizes that disagree with each other or with the intrinsics)
// throws IoError naming the file and the problem.
//
// Naming rule (findRgbdCompanions), for a frame FRAME = DIR/STEM.EXT:
//   depth:      STEM_C.* -> STEM_D_depth_u16.png (GRAP Azure Kinect recordings);
//               STEM_rgb.* -> STEM_depth.tiff|png (PCL grabber);
//               otherwise STEM_depth.png|tiff|tif
//   intrinsics: STEM.intrinsics.json|yaml|yml, then (for STEM_C / STEM_rgb, the
//               base stem too) BASE.intrinsics.json, BASE.xml (PCL grabber),
//               then DIR/intrinsics.json|yaml|yml|xml
// The first existing candidate is taken; a missing one is left empty.
#include <optional>
#include <string>

#include "framework/cloud.h"
#include "rgbd/rgbd_frame.h"

namespace orchard {

CameraIntrinsics loadIntrinsics(const std::string& path);
// Throws IoError(path, ...) on a non-finite or non-positive focal length, a
// non-positive size, a principal point outside the image or a bad depth unit.
void validateIntrinsics(const CameraIntrinsics& k, const std::string& path);

// A 16-bit (or 8-bit, widened) single-channel depth image; IoError otherwise.
cv::Mat readDepthImage(const std::string& path);
// A colour image as BGR CV_8UC3 (grey is expanded, alpha dropped), or the rgb
// field of an organized coloured cloud (.pcd/.ply) as that image.
cv::Mat readColorImage(const std::string& path);

// Reads the three files and checks that colour, depth and intrinsics sizes
// agree (intrinsics without a size, as in the grabber XML, take the images').
RgbdFrame readRgbdFrame(const std::string& colorPath, const std::string& depthPath,
                        const std::string& intrinsicsPath);

struct RgbdPaths {
  std::string color, depth, intrinsics;  // empty: not found
};
RgbdPaths findRgbdCompanions(const std::string& framePath);

// A colour image's depth and intrinsics: the paths given, else the naming
// rule's; IoError naming the image and what is missing.
RgbdPaths requireRgbdCompanions(const std::string& colorPath, const std::string& depth = "",
                                const std::string& intrinsics = "");
// The image's RGB-D frame with those companions.
RgbdFrame readRgbdFrameBeside(const std::string& colorPath);

// True for image extensions readColorImage takes without PCL (.png .jpg .jpeg
// .tif .tiff .bmp .ppm).
bool isImagePath(const std::string& path);

// The organized camera-frame cloud of a frame (width x height, NaN where the
// depth is 0), rgb 0xRRGGBB per pixel. Throws Error when sizes disagree.
PointCloud rgbdToCloud(const RgbdFrame& frame);

// Intrinsics of an organized cloud that was made by a pinhole projection (as
// RGB-D clouds are): fx, cx from u = fx x/z + cx and fy, cy likewise, by least
// squares over the valid points. nullopt when the cloud is not organized, has
// too few points, or the fit leaves more than maxResidualPx of error anywhere
// (then the cloud is not a pinhole image and pixel-grid methods do not apply).
std::optional<CameraIntrinsics> estimateIntrinsics(const PointCloud& cloud, double maxResidualPx = 0.05);

}  // namespace orchard
