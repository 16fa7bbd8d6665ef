// `sensor reobserve` and `demo`.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli_common.h"
#include "framework/atomic_file.h"
#include "framework/errors.h"
#include "io/cloud_io.h"
#include "synth/orchard_scene.h"
#include "registry/pipelines.h"

namespace orchard::cli {
namespace {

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
  std::vector<std::string> pipelines;  // empty: every pipeline
  std::vector<std::string> layouts;    // empty: each pipeline's own scenes
  std::uint64_t seed = 1;
  std::string outDir;
  ParamOptions params;
};

// The built-in demo: each pipeline on its synthetic scenes, scored against
// their exact ground truth. --preset and --set apply to the pipelines that
// have those keys.
void runDemo(const DemoOptions& o) {
  std::vector<const PipelineInterface*> shown;
  if (o.pipelines.empty()) shown = pipelines();
  for (const auto& id : o.pipelines) shown.push_back(&pipelineById(id));
  for (const PipelineInterface* p : shown) {
    DemoRequest r{o.params.build(p->defaultParams(), p->id(), true), o.seed, o.layouts, o.outDir};
    p->demo(r, std::cout);
  }
}

}  // namespace

void addToolCommands(CLI::App& app) {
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
  auto* demo = app.add_subcommand("demo", "Run every pipeline (or those named) on its built-in synthetic scenes and score it");
  std::vector<std::string> ids;
  for (const PipelineInterface* p : pipelines()) ids.push_back(p->id());
  demo->add_option("pipeline", dop->pipelines, "Pipelines to show (" + pipelineIds() + "; default all)")
      ->check(CLI::IsMember(ids));
  demo->add_option("--pipelines", dop->pipelines, "Same as the positional pipelines")->check(CLI::IsMember(ids));
  demo->add_option("--layouts", dop->layouts, "Scenes to show (orchard layouts of the trunk demo)");
  demo->add_option("--scene-seed", dop->seed, "Seed of the synthetic scenes (--seed is the pipeline's)");
  demo->add_option("--out-dir", dop->outDir, "Also write the clouds and ground truth here");
  dop->params.add(*demo);
  demo->callback([dop] { runDemo(*dop); });
}

}  // namespace orchard::cli
