#pragma once
// The monocular trunk segmentation of ISCC 2019 (Sec. III), stage by stage.
// Each image of a pair is segmented on its own. Every stage keeps its output
// for the GUI's layers; the parameters are described once, next to each
// stage's struct (bindings()), and read by the pipeline (stereo_pipeline.h).
//
// The paper is vague or self-contradictory in places; the readings chosen are
// those of ../shared/specs/stereo-trunks-iscc2019.md, each stated at the stage
// and tested (tests/core/stereo): the carrier of Eq. 1 runs along columns
// (as printed it detects horizontal bars), kernels are normalised to zero
// mean and unit L1 so the NMS compares like with like, a valley is a run
// under alpha of the normalised curve, Eq. 8 combines by AND by default (OR
// as printed: with lambda1 = 5 it is almost a no-op), Eq. 11 is read as a
// re-check that only narrows the sky discard (the literal form removes most
// of the trunk), and vertical continuity is column-wise.
#include <opencv2/core.hpp>
#include <vector>

#include "framework/cancel.h"
#include "framework/param_bindings.h"

namespace orchard::stereo {

// Stage 1-2 (Sec. III, Eq. 1-2): horizontal slices and the contrast-kernel
// bank.
struct ContrastBankParams {
  int sliceHeight = 20;   // rows per slice ("20 rows x d columns")
  double kernelScale = 0;  // the sizes 8..84 times this; 0: width / 384 (the paper's images)
  enum class Envelope { Literal, Half, Full } envelope = Envelope::Half;  // Gaussian sigma_u^2: s, (s/2)^2, s^2
  static const ParamBindings<ContrastBankParams>& bindings();
  static const ParamSpecList& specs();
};
// The paper's kernel sizes s_x (half-widths: the kernel spans 2 s_x + 1
// columns and its dark-matching central lobe is s_x wide).
const std::vector<int>& paperKernelSizes();
// The horizontal profile of one kernel (zero mean, sum |h| = 1).
std::vector<float> contrastKernel(int halfWidth, ContrastBankParams::Envelope envelope);

struct Band {
  int row0 = 0, rows = 0;
  std::vector<int> sizes;                  // the kernel half-widths used
  std::vector<std::vector<float>> curves;  // per size: the column curve (Eq. 2), grey levels
};
// Eq. 2's curve of each kernel on each slice. Because only column sums are
// used, the 2-D convolution reduces to a 1-D correlation of the slice's
// column-mean profile with the kernel's horizontal profile (exact for the
// vertically constant kernel of the literal Eq. 1, and the vertical envelope
// only scales the curve); the border replicates, as zero padding would make
// the image sides look like dark trunks.
std::vector<Band> contrastCurves(const cv::Mat& grey, const ContrastBankParams& p, const CancelToken& cancel = {});

// Stage 3 (Sec. III, alpha): valleys of each curve to boxes.
struct ValleyParams {
  double alpha = 0.4;
  static const ParamBindings<ValleyParams>& bindings();
  static const ParamSpecList& specs();
};
struct Box {
  int x0 = 0, x1 = 0;  // columns [x0, x1)
  int row0 = 0, rows = 0;
  int size = 0;        // kernel half-width that found it
  double score = 0;    // contrast depth: median(curve) - min over the run, grey levels
  int band = 0;
};
// A valley is a maximal run of columns where the curve, normalised to [0, 1]
// on its slice, is below alpha (higher alpha: more and wider valleys, as the
// paper says).
std::vector<Box> valleyBoxes(const std::vector<Band>& bands, const ValleyParams& p);

// Stage 4 (GreedyNMS [22]): per slice, across sizes.
struct NmsParams {
  double iou = 0.3;
  static const ParamBindings<NmsParams>& bindings();
  static const ParamSpecList& specs();
};
// Boxes by descending score, each kept unless it overlaps a kept box of its
// slice by more than `iou` (1-D interval IoU: a slice's boxes share rows).
std::vector<Box> suppressOverlaps(std::vector<Box> boxes, const NmsParams& p);

// Stage 5 (Eq. 3-4): bright points removed per box.
struct BrightParams {
  double k = 3;  // a pixel is dropped when V >= mean + k sigma of its box
  static const ParamBindings<BrightParams>& bindings();
  static const ParamSpecList& specs();
};
struct BrightResult {
  cv::Mat kept;     // CV_8U: pixels of the boxes that stay
  cv::Mat removed;  // CV_8U: pixels of the boxes dropped as bright
};
// V = max(R, G, B) / 255; sigma with n - 1 (Eq. 3).
BrightResult removeBrightPoints(const cv::Mat& bgr, const std::vector<Box>& boxes, const BrightParams& p);

// Stage 6 (Eq. 5-8): the global MAD test on brightness V and greenness U.
struct MadParams {
  double lambda1 = 5;    // x mean absolute deviation of V
  double lambda2 = 1.3;  // x mean absolute deviation of U
  enum class Combine { Or, And } combine = Combine::And;  // Eq. 8 prints OR
  static const ParamBindings<MadParams>& bindings();
  static const ParamSpecList& specs();
};
// U = G max(G - R, 0) max(G - B, 0), RGB in [0, 1] (Eq. 7). Returns the
// pixels of `mask` that fail (the rejects).
cv::Mat madRejects(const cv::Mat& bgr, const cv::Mat& mask, const MadParams& p);

// Stage 7 (Eq. 9-11): bright blue "energy" (sky).
struct SkyParams {
  // ReCheck: T = T0 or (H > S and H > V) -- only bright blue pixels are
  // discarded, as the text intends. Literal: T = (T0 != [H > S]) and
  // (T0 != [H > V]) as printed (it removes grey bark too). T0Only: Eq. 10
  // alone. Off: no sky test.
  enum class Reading { ReCheck, Literal, T0Only, Off } reading = Reading::ReCheck;
  static const ParamBindings<SkyParams>& bindings();
  static const ParamSpecList& specs();
};
// CV_8U over the whole image: 255 where T = 0 (the test discards the pixel).
// HSV with all channels in [0, 1] (H = hue / 360): Eq. 11 compares H with S
// and V directly, so the units matter.
cv::Mat skyDiscard(const cv::Mat& bgr, const SkyParams& p);

// Stage 8 (Sec. III last paragraph): vertical continuity below row gamma H.
struct ContinuityParams {
  double gamma = 0.4;   // border row = round(gamma H); the paper used 0.2 or 0.4
  int opening = 5;      // elliptic opening element, px (0: none); the paper gives none
  enum class Mode { Column, Components } mode = Mode::Column;
  static const ParamBindings<ContinuityParams>& bindings();
  static const ParamSpecList& specs();
};
// Rows above the border stay. Below it, after the opening, a pixel stays
// only if it is connected straight up through foreground to a foreground
// pixel of the row above the border (Column), or its 8-connected component
// touches such a pixel (Components: lets grass stick to the trunk's base).
cv::Mat verticalContinuity(const cv::Mat& mask, const ContinuityParams& p);

// Everything one image's segmentation produced, for the GUI and reports.
struct Segmentation {
  cv::Mat grey;
  std::vector<Band> bands;
  std::vector<Box> valleys;    // every size, before suppression
  std::vector<Box> boxes;      // after suppression
  cv::Mat afterBright;         // the boxes' pixels that stage 5 kept
  cv::Mat brightRemoved;       // stage 5's dropped pixels
  cv::Mat afterMad;            // what stage 6 kept
  cv::Mat madRejected;         // stage 6's rejects
  cv::Mat sky;                 // stage 7 over the whole image (255 = discard)
  cv::Mat beforeContinuity;    // the mask entering stage 8
  cv::Mat continuityCut;       // pixels stage 8 removed
  cv::Mat mask;                // final: 255 = trunk
  int borderRow = 0;           // stage 8's border row
};

// Every stage's parameters (tests, benchmarks, tools; the pipeline reads each
// stage's own).
struct SegmentationParams {
  ContrastBankParams bank;
  ValleyParams valley;
  NmsParams nms;
  BrightParams bright;
  MadParams mad;
  SkyParams sky;
  ContinuityParams continuity;
  static SegmentationParams from(const ParamSet& values);
  static ParamSpecList specs();  // in stage order
};

// The stages one at a time, each filling its part of `seg` from the parts
// before it (the pipeline caches between them).
void segmentBank(Segmentation& seg, const cv::Mat& bgr, const ContrastBankParams& p, const CancelToken& cancel = {});
void segmentValleys(Segmentation& seg, const ValleyParams& p);
void segmentNms(Segmentation& seg, const NmsParams& p);
void segmentBright(Segmentation& seg, const cv::Mat& bgr, const BrightParams& p);
void segmentMad(Segmentation& seg, const cv::Mat& bgr, const MadParams& p);
void segmentSky(Segmentation& seg, const cv::Mat& bgr, const SkyParams& p);
void segmentContinuity(Segmentation& seg, const ContinuityParams& p);
// All of them.
Segmentation segmentTrunk(const cv::Mat& bgr, const SegmentationParams& p, const CancelToken& cancel = {});

// I_s: the image with every non-trunk pixel black.
cv::Mat segmentedImage(const cv::Mat& bgr, const cv::Mat& mask);

}  // namespace orchard::stereo
