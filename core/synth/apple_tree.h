#pragma once
// Synthetic apple trees with exact ground truth: a trellis wall (espaliered
// trees trained flat along wires, as in the orchards of the apple RGB-D paper,
// Biosystems Eng. 2016) of leaves, branches, wires, a post and red, bicoloured
// and green apples of known centres and diameters, some touching in bunches,
// some partly hidden by leaves, seen by a virtual Kinect-like RGB-D camera
// (apple_camera.h). Tests and demos of the apple pipeline run on these scenes.
//
// Everything is laid out directly in the camera frame (OpenCV axes: x right,
// y down, z forward, metres): the camera faces the wall squarely, as the
// paper's camera faced the fruit wall.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "annotation/apple_truth.h"

namespace orchard {

// The virtual RGB-D camera. Defaults: the paper's Kinect (640x480, 57 deg
// horizontal field of view) with Kinect v2 / Azure Kinect time-of-flight
// depth artefacts; hd720() is a 1280x720 Azure-Kinect-like view.
struct AppleCamera {
  int width = 640, height = 480;
  double hfovDeg = 57;
  bool noise = true;  // false: ideal colour and depth (only shading and mm quantisation)
  // Depth noise sigma = depthNoiseAt1m * z^2 (m): time-of-flight noise grows
  // with the square of distance (falling return amplitude); 1.5 mm at 1 m is
  // the figure the paper quotes (Khoshelham & Elberink 2012). Part of the
  // variance is smooth across the image, as the sensors' own filtering leaves it.
  double depthNoiseAt1m = 0.0015;
  double correlatedNoise = 0.4;  // share of the noise variance that is smooth
  // Pixels at a depth jump (> 2 cm + 2 % of z to a 4-neighbour): a ToF pixel
  // straddling two surfaces mixes their returns. flyingPixels of them get an
  // in-between depth, edgeDropout of them are invalidated (the SDK's filter).
  double flyingPixels = 0.25;
  double edgeDropout = 0.35;
  // Time-of-flight returns too weak to measure give no depth: amplitude ~
  // nirReflectance * |cos(incidence)| / z^2 (z in m). Below amplitudeMin a pixel
  // always drops out, above 2 * amplitudeMin never: so apple rims (grazing),
  // dark bark and wires lose depth first, and far surfaces become speckled.
  double amplitudeMin = 0.02;
  double randomDropout = 0.003;   // isolated invalid pixels
  double irBaseline = 0.05;       // m, depth camera to the right of the colour camera:
                                  // registration leaves a shadow without depth beside
                                  // foreground edges; 0 disables
  double minZ = 0.5, maxZ = 4.5;  // m, valid depth range (Kinect v2 / Azure NFOV)
  double colourNoise = 2.5;       // 8-bit counts, per channel, plus shot noise
  bool colourBlur = true;         // the colour optics' softness mixes colours across edges
  // Ground-truth policy: an apple with fewer visible pixels is left out of the
  // truth (nobody can be asked to find it); one with at least fullVisible of
  // its projected disc visible (in the image, not hidden) is Full, else Partial.
  int minVisiblePixels = 20;
  double fullVisible = 0.95;

  static AppleCamera kinect640() { return {}; }
  static AppleCamera hd720() {
    AppleCamera c;
    c.width = 1280;
    c.height = 720;
    c.hfovDeg = 75;
    return c;
  }
};

struct AppleTreeOptions {
  std::uint64_t seed = 1;  // same seed and options -> identical scene and frame
  int redApples = 12;
  int bicolouredApples = 6;
  int greenApples = 5;
  double bunchFraction = 0.35;    // share of apples hanging in bunches of 2-3 touching fruit
  double occludedFraction = 0.2;  // share of apples given a leaf hanging in front of them
  double leafDensity = 450;       // leaves per m^2 of wall (an espalier's thin canopy)
  double cameraDistance = 1.1;    // m, camera to the trellis plane (trunks and wires)
  double fruitDepth = 0.3;        // apple centres lie up to this far in front of the trellis
  double minDiameter = 0.06, maxDiameter = 0.09;  // m
  bool trellisPost = true;        // a wooden post somewhere in the view (half of the seeds)
  AppleCamera camera;
};

// The scene as primitives (camera frame). Colours are 8-bit RGB under unit
// illumination; the camera shades them.
struct AppleSceneGeometry {
  struct Apple {
    Eigen::Vector3d centre{0, 0, 0};
    double radius = 0.035;
    Eigen::Vector3d base{0, 0, 0};   // ground colour
    Eigen::Vector3d blush{0, 0, 0};  // red over-colour (red apples: stripes; bicoloured: blush)
    double blushShare = 0;           // blush where dot(n, blushAxis) > 1 - 2 * blushShare (+ streaks)
    Eigen::Vector3d blushAxis{0, 0, -1};
    double illumination = 1;         // fruit deep in the canopy get less light
    std::uint32_t pattern = 0;       // seed of the per-pixel streaks
    int bunch = -1;                  // bunch index, -1 when single
  };
  struct Leaf {  // a thin ellipsoid
    Eigen::Vector3d centre{0, 0, 0};
    Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // rows: unit axes (length, width, normal)
    Eigen::Vector3d semi{0.035, 0.018, 0.0015};          // semi-axes along those rows
    Eigen::Vector3d colour{0, 0, 0};
    double illumination = 1;
  };
  enum class StickKind : std::uint8_t { Branch, Trellis };
  struct Stick {  // capsule: trunks, branches, stems, wires, posts
    Eigen::Vector3d a{0, 0, 0}, b{0, 0, 0};
    double radius = 0.01;
    Eigen::Vector3d colour{0, 0, 0};
    StickKind kind = StickKind::Branch;
    double nir = 0.35;  // near-infrared reflectance (apples ~0.65 and leaves ~0.5 are fixed)
  };
  std::vector<Apple> apples;
  std::vector<Leaf> leaves;
  std::vector<Stick> sticks;
  double groundY = 1.2;  // ground plane y = groundY (camera height above ground)
  double backZ = 4.0;    // the next row's canopy, a plane z = backZ
};

struct AppleScene {
  AppleSceneGeometry geometry;
  // One entry per geometry.apples[i] (same order): id "apple-<i>", kind, centre,
  // diameter; visibility Unknown and no box until a camera sees the scene.
  AppleTruthList truth;
};

// Deterministic in options (including seed). Apples never interpenetrate each
// other, the trunks or the branches; apples of a bunch touch exactly
// (centre distance = sum of radii).
AppleScene buildAppleTree(const AppleTreeOptions& options);

}  // namespace orchard
