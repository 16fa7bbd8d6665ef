// `synth orchard`, `sensor reobserve` and `demo`.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "apples/apple_batch.h"
#include "cli_common.h"
#include "eval/trunk_eval.h"
#include "framework/atomic_file.h"
#include "framework/errors.h"
#include "io/cloud_io.h"
#include "synth/apple_camera.h"
#include "synth/orchard_scene.h"
#include "trunks/trunk_batch.h"

namespace orchard::cli {
namespace {

struct SynthOptions {
  std::string layout = "plum-winter";
  std::uint64_t seed = 1;
  std::string out, gt;
  OrchardSceneOptions scene;
  bool optical = false;
};

void addSceneOptions(CLI::App& cmd, OrchardSceneOptions& s) {
  cmd.add_option("--yaw", s.cameraYawDeg, "Camera heading relative to the rows, deg");
  cmd.add_option("--pitch", s.cameraPitchDeg, "Camera downward pitch, deg");
  cmd.add_option("--height", s.cameraHeight, "Camera height above ground, m")->check(CLI::Range(0.2, 10.0));
  cmd.add_option("--lateral", s.cameraLateral, "Camera offset from the centre line between rows, m");
  cmd.add_option("--slope", s.slopeDeg, "Ground slope, deg");
  cmd.add_option("--grass", s.grassPatches, "Patches of tall grass")->check(CLI::Range(0, 1000));
  cmd.add_option("--obstacles", s.obstacles, "Non-tree obstacles")->check(CLI::Range(0, 1000));
  cmd.add_option("--width", s.camera.width, "Image width, pixels")->check(CLI::Range(16, 8192));
  cmd.add_option("--height-px", s.camera.height, "Image height, pixels")->check(CLI::Range(16, 8192));
  cmd.add_option("--noise", s.camera.noiseCoeff, "Depth noise: sigma = noise * range^2, m");
}

void runSynth(SynthOptions o) {
  o.scene.layout = orchardLayout(o.layout);
  o.scene.seed = o.seed;
  o.scene.camera.opticalFrame = o.optical;
  const SyntheticFrame frame = renderOrchard(o.scene);
  saveCloud(frame.cloud, o.out);
  if (!o.gt.empty()) saveFrameTruth(frame.truth, o.gt);
  int visible = 0;
  for (const auto& t : frame.truth.trunks) visible += t.visible;
  std::cout << o.out << ": " << frame.cloud.countFinite() << " points; " << visible << " visible trunks of "
            << frame.truth.trunks.size() << "\n";
}

struct ReobserveOptions {
  std::string in, out;
  std::vector<double> pose{0, 0, 1.5, 0, 10};
  std::uint64_t seed = 1;
  VirtualCamera camera;
};

void runReobserve(const ReobserveOptions& o) {
  const PointCloud world = loadCloud(o.in);
  SensorPose pose{o.pose[0], o.pose[1], o.pose[2], o.pose[3], o.pose[4]};
  const PointCloud seen = reobserveCloud(world, pose, o.camera, o.seed);
  saveCloud(seen, o.out);
  std::cout << o.out << ": " << seen.countFinite() << " of " << world.size() << " points seen\n";
}

struct DemoOptions {
  std::vector<std::string> pipelines{"trunks", "apples"};
  std::vector<std::string> layouts{"plum-winter", "plum-spring", "walnut-spring", "almond-spring"};
  std::uint64_t seed = 1;
  std::string outDir;
  ParamOptions params;
};

// The built-in demo: synthetic orchards of the paper's Table I, detected and
// scored against their exact ground truth.
// Apples on the synthetic trees (seeds 1..4, 640x480 Kinect-like camera), at
// the pipeline's defaults: Table 1/2 and Table 3 of the paper's layout.
void runAppleDemo(const DemoOptions& o) {
  ParamSet params = apples::applePipeline().defaultParams();
  if (o.params.seed >= 0) params.set("seed", static_cast<double>(o.params.seed));
  std::vector<apples::AppleBatchInput> inputs;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    AppleTreeOptions tree;
    tree.seed = o.seed * 1000 + seed;
    SyntheticAppleFrame f = renderAppleTree(tree);
    apples::AppleBatchInput in;
    in.name = "apple-tree-" + std::to_string(tree.seed);
    in.frame.rgbd = std::make_shared<const RgbdFrame>(std::move(f.frame));
    in.truth = std::move(f.truth);
    inputs.push_back(std::move(in));
  }
  const auto result = apples::runAppleBatch(inputs, params, 1, apples::AppleEvalOptions{});
  double ms = 0;
  for (const auto& f : result.frames) ms += f.results["timings_ms"]["total"].get<double>();
  std::cout << apples::appleEvaluationMarkdown(*result.total, "Synthetic apple trees (4 frames, 640x480; green "
                                                               "apples are not red: the paper's filter drops them)")
            << "Mean pipeline time per frame: " << ms / result.frames.size() << " ms\n\n";
}

void runDemo(const DemoOptions& o) {
  const ParamSet params = o.params.build(trunks::trunkPipeline().defaultParams(), "trunks");
  TrunkEvalOptions evalOpt;
  const auto wants = [&o](const char* p) { return std::find(o.pipelines.begin(), o.pipelines.end(), p) != o.pipelines.end(); };
  if (wants("apples")) runAppleDemo(o);
  if (!wants("trunks")) return;
  for (const auto& name : o.layouts) {
    std::vector<trunks::TrunkBatchInput> inputs;
    for (double yaw : {0.0, 35.0, -35.0, 90.0, -90.0}) {
      OrchardSceneOptions scene;
      scene.layout = orchardLayout(name);
      scene.seed = o.seed;
      scene.cameraYawDeg = yaw;
      SyntheticFrame frame = renderOrchard(scene);
      std::ostringstream id;
      id << name << "-yaw" << yaw;
      if (!o.outDir.empty()) {
        std::filesystem::create_directories(o.outDir);
        saveCloud(frame.cloud, o.outDir + "/" + id.str() + ".pcd");
        saveFrameTruth(frame.truth, o.outDir + "/" + id.str() + ".truth.json");
      }
      inputs.push_back({id.str(), std::make_shared<PointCloud>(std::move(frame.cloud)), frame.truth});
    }
    const auto result = trunks::runTrunkBatch(inputs, params, 1, evalOpt);
    double ms = 0;
    for (const auto& f : result.frames) ms += f.results["timings_ms"]["total"].get<double>();
    std::cout << evaluationMarkdown(*result.total, name + " (seed " + std::to_string(o.seed) + ", 5 views)")
              << "Mean pipeline time per frame: " << ms / result.frames.size() << " ms\n\n";
  }
}

}  // namespace

void addToolCommands(CLI::App& app) {
  auto* synth = app.add_subcommand("synth", "Synthetic scenes with exact ground truth");
  synth->require_subcommand(1);
  auto so = std::make_shared<SynthOptions>();
  auto* orchardCmd = synth->add_subcommand("orchard", "Render an orchard seen by a virtual ZED stereo camera");
  orchardCmd->add_option("--preset", so->layout, "Layout: plum-winter, plum-spring, walnut-spring, almond-spring, plum-v-winter");
  orchardCmd->add_option("--seed", so->seed, "Seed");
  orchardCmd->add_option("--out", so->out, "Cloud to write (.pcd .ply .xyz .las)")->required();
  orchardCmd->add_option("--gt", so->gt, "Ground-truth JSON to write");
  orchardCmd->add_flag("--optical", so->optical, "Write camera-optical axes (x right, y down, z forward)");
  addSceneOptions(*orchardCmd, so->scene);
  orchardCmd->callback([so] { runSynth(*so); });

  auto* sensor = app.add_subcommand("sensor", "Virtual sensors");
  sensor->require_subcommand(1);
  auto ro = std::make_shared<ReobserveOptions>();
  auto* re = sensor->add_subcommand("reobserve", "Re-observe a cloud (e.g. a laser scan) from one viewpoint, with occlusion");
  re->add_option("cloud", ro->in, "Input cloud")->required();
  re->add_option("--pose", ro->pose, "x,y,z,yaw_deg,pitch_deg in the cloud's frame")->delimiter(',')->expected(5);
  re->add_option("--out", ro->out, "Cloud to write")->required();
  re->add_option("--seed", ro->seed, "Seed for noise and dropouts");
  re->add_option("--width", ro->camera.width, "Image width, pixels");
  re->add_option("--height-px", ro->camera.height, "Image height, pixels");
  re->add_option("--hfov", ro->camera.hfovDeg, "Horizontal field of view, deg");
  re->add_option("--noise", ro->camera.noiseCoeff, "Depth noise: sigma = noise * range^2, m");
  re->callback([ro] { runReobserve(*ro); });

  auto dop = std::make_shared<DemoOptions>();
  auto* demo = app.add_subcommand("demo", "Detect apples and trunks in the built-in synthetic scenes and score them");
  demo->add_option("--layouts", dop->layouts, "Orchard layouts to show (trunks)");
  demo->add_option("--pipelines", dop->pipelines, "Pipelines to show (--preset/--set apply to trunks)")
      ->check(CLI::IsMember({"trunks", "apples"}));
  demo->add_option("--scene-seed", dop->seed, "Seed of the synthetic scenes (--seed is the pipeline's)");
  demo->add_option("--out-dir", dop->outDir, "Also write the clouds and ground truth here");
  dop->params.add(*demo);
  demo->callback([dop] { runDemo(*dop); });
}

}  // namespace orchard::cli
