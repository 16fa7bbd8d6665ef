// `synth apples`: a synthetic apple tree seen by the virtual Kinect-like RGB-D
// camera, written as an RGB-D frame (colour PNG, 16-bit depth PNG in mm,
// intrinsics.json) with its ground truth in the frame-truth sidecar.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "annotation/frame_truth.h"
#include "cli_common.h"
#include "framework/errors.h"
#include "synth/apple_camera.h"

namespace orchard::cli {
namespace {

struct SynthApplesOptions {
  AppleTreeOptions tree;
  std::string outDir, name;
  bool hd = false, ideal = false;
};

void writeImage(const std::string& path, const cv::Mat& image) {
  if (!cv::imwrite(path, image)) throw IoError(path, "cannot write the image");
}

void runSynthApples(SynthApplesOptions o) {
  if (o.hd) o.tree.camera = AppleCamera::hd720();
  o.tree.camera.noise = !o.ideal;
  if (o.name.empty()) o.name = "apples_s" + std::to_string(o.tree.seed);
  const SyntheticAppleFrame f = renderAppleTree(o.tree);
  std::filesystem::create_directories(o.outDir);
  const std::string base = (std::filesystem::path(o.outDir) / o.name).string();
  const std::string colourPath = base + "_C.png";
  writeImage(colourPath, f.frame.color);
  writeImage(base + "_D_depth_u16.png", f.frame.depth);
  const CameraIntrinsics& K = f.frame.intrinsics;
  const nlohmann::json intr = {{"fx", K.fx},         {"fy", K.fy},         {"cx", K.cx},
                               {"cy", K.cy},         {"width", K.width},   {"height", K.height},
                               {"depth_unit_m", K.depthUnitM}};
  // One folder holds one camera, as the RGB-D recordings do: never overwrite
  // the intrinsics of other frames with different ones.
  const std::string intrPath = (std::filesystem::path(o.outDir) / "intrinsics.json").string();
  if (std::filesystem::exists(intrPath)) {
    std::ifstream in(intrPath);
    const nlohmann::json old = nlohmann::json::parse(in, nullptr, false);
    if (old != intr) throw IoError(intrPath, "holds another camera's intrinsics; write to another folder");
  }
  writeOutput(intrPath, intr.dump(2) + "\n");
  FrameTruth truth;
  truth.frame = std::filesystem::path(colourPath).filename().string();
  truth.source = "orchardlab synth apples, seed " + std::to_string(o.tree.seed) + (o.ideal ? ", ideal sensor" : "");
  truth.apples = f.truth;
  const std::string truthPath = sidecarPathFor(colourPath);
  saveFrameTruth(truth, truthPath);
  int full = 0;
  for (const AppleTruth& t : f.truth) full += t.visibility == AppleVisibility::Full;
  std::cout << colourPath << ": " << K.width << "x" << K.height << ", " << f.truth.size() << " apples (" << full
            << " fully visible); truth " << truthPath << "\n";
}

}  // namespace

void addSynthAppleCommands(CLI::App& app) {
  CLI::App* synth = app.get_subcommand("synth");  // made by addToolCommands
  auto o = std::make_shared<SynthApplesOptions>();
  auto* cmd = synth->add_subcommand("apples", "Render a trellis apple tree seen by a virtual Kinect-like RGB-D camera");
  cmd->add_option("--seed", o->tree.seed, "Seed (same seed, same frame)");
  cmd->add_option("--out", o->outDir, "Folder for NAME_C.png, NAME_D_depth_u16.png, intrinsics.json, NAME_C.truth.json")
      ->required();
  cmd->add_option("--name", o->name, "Frame name (default apples_s<seed>)");
  cmd->add_option("--red", o->tree.redApples, "Red apples")->check(CLI::Range(0, 500));
  cmd->add_option("--bicoloured", o->tree.bicolouredApples, "Bicoloured apples")->check(CLI::Range(0, 500));
  cmd->add_option("--green", o->tree.greenApples, "Green apples")->check(CLI::Range(0, 500));
  cmd->add_option("--bunch-fraction", o->tree.bunchFraction, "Share of apples in bunches of 2-3")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--occluded-fraction", o->tree.occludedFraction, "Share of apples with a leaf in front")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--leaf-density", o->tree.leafDensity, "Leaves per m^2 of wall")->check(CLI::Range(0.0, 5000.0));
  cmd->add_option("--distance", o->tree.cameraDistance, "Camera to trellis plane, m")->check(CLI::Range(0.6, 4.0));
  cmd->add_flag("--hd", o->hd, "1280x720, 75 deg (Azure-Kinect-like) instead of 640x480, 57 deg (Kinect)");
  cmd->add_flag("--ideal", o->ideal, "No sensor noise, dropouts or flying pixels");
  cmd->callback([o] { runSynthApples(*o); });
}

}  // namespace orchard::cli
