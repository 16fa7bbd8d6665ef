// `sensor reobserve` and `demo`.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "cli_common.h"
#include "framework/atomic_file.h"
#include "framework/errors.h"
#include "io/cloud_io.h"
#include "annotation/frame_truth.h"
#include "forestry/stem_map.h"
#include "synth/orchard_scene.h"
#include "synth/reobserve_frame.h"
#include "synth/sensor_presets.h"
#include "synth/viewpoint_check.h"
#include "registry/pipelines.h"

namespace orchard::cli {
namespace {

struct ReobserveOptions {
  std::string in, out;
  std::vector<double> pose{0, 0, 1.5, 0, 10};
  bool aboveGround = false;  // pose z is the height above the ground under (x, y)
  std::uint64_t seed = 1;
  std::string sensor = "zed";
  VirtualCamera camera;      // the preset's, then what the flags below change
  std::optional<int> width, height;
  std::optional<double> hfov, noise;
};

// The scan's tree map (its sidecar, in the scan's x, y) is carried into the
// view's ground frame beside the output, as the GUI's "view it as a sensor".
void runReobserve(const ReobserveOptions& o) {
  const PointCloud world = loadCloud(o.in);
  VirtualCamera camera = sensorPreset(o.sensor).camera;
  if (o.width) camera.width = *o.width;
  if (o.height) camera.height = *o.height;
  if (o.hfov) camera.hfovDeg = *o.hfov;
  if (o.noise) camera.noiseCoeff = *o.noise;
  SensorPose pose{o.pose[0], o.pose[1], o.pose[2], o.pose[3], o.pose[4]};
  if (o.aboveGround) pose.z += groundHeightAt(world, pose.x, pose.y);
  std::optional<FrameTruth> map;
  const std::string sidecar = sidecarPathFor(o.in);
  if (std::filesystem::exists(sidecar)) map = loadFrameTruth(sidecar);
  ReobservedFrame f = reobserveFrame(world, map, pose, camera, o.seed);
  saveCloud(f.cloud, o.out);
  std::cout << o.out << ": " << f.cloud.countFinite() << " of " << world.size() << " points seen";
  if (f.truth) {
    f.truth->source = "re-observed from " + o.in + " (" + o.sensor + ")";
    f.truth->frame = std::filesystem::path(o.out).filename().string();
    saveFrameTruth(*f.truth, sidecarPathFor(o.out));
    std::cout << "; " << f.truth->trunks.size() << " trees of the map in view, written to " << sidecarPathFor(o.out);
  }
  std::cout << "\n";
}

struct StemOptions {
  std::string in, out;
  forestry::StemMapOptions map;
  std::vector<double> slice{1.0, 1.6};
};

// The scan's tree map, written where `sensor reobserve` and the GUI read it
// (the scan's sidecar) unless --out says otherwise; an existing file is
// refused rather than overwritten (it may be the user's own inventory).
void runStems(StemOptions o) {
  const PointCloud scan = loadCloud(o.in);
  o.map.sliceLow = o.slice[0];
  o.map.sliceHigh = o.slice[1];
  const forestry::StemMap map = forestry::mapStems(scan, o.map);
  const std::string out = o.out.empty() ? sidecarPathFor(o.in) : o.out;
  if (std::filesystem::exists(out)) throw Error(out + ": exists; remove it or give --out");
  saveFrameTruth(forestry::stemMapTruth(map, std::filesystem::path(o.in).filename().string(), o.map), out);
  std::cout << o.in << ": " << map.stems.size() << " stems (" << map.sections << " sections in the "
            << o.map.sliceLow << "-" << o.map.sliceHigh << " m slice, " << map.rejected << " without a circle), written to "
            << out << "\n";
  for (const auto& s : map.stems)
    std::cout << "  x " << s.x << "  y " << s.y << "  diameter " << s.diameter << " m  (" << s.octants << "/8 sides, rms "
              << s.rms << " m)\n";
}

void runViewCheck(const std::vector<std::string>& clouds) {
  for (const std::string& path : clouds) {
    const ViewpointCheck c = checkViewpoint(loadCloud(path));
    std::cout << path << ": " << (c.singleView ? "one sensor's view" : "not one sensor's view: " + c.reason)
              << " (nearest 1 % at " << c.nearestRange << " m, " << 100 * c.behindFraction << " % behind)\n";
  }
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
  re->add_flag("--above-ground", ro->aboveGround, "The pose's z is the height above the ground under x, y");
  re->add_option("--seed", ro->seed, "Seed for noise and dropouts");
  std::vector<std::string> sensorIds;
  for (const auto& p : sensorPresets()) sensorIds.push_back(p.id);
  re->add_option("--sensor", ro->sensor, "Sensor preset (" + sensorPresetIds() + "; default zed)")
      ->check(CLI::IsMember(sensorIds));
  re->add_option("--width", ro->width, "Image width, pixels (overrides the preset)");
  re->add_option("--height-px", ro->height, "Image height, pixels (overrides the preset)");
  re->add_option("--hfov", ro->hfov, "Horizontal field of view, deg (overrides the preset)");
  re->add_option("--noise", ro->noise, "Depth noise: sigma = noise * range^2, m (overrides the preset)");
  re->callback([ro] { runReobserve(*ro); });
  auto so = std::make_shared<StemOptions>();
  auto* stems = sensor->add_subcommand("stems", "A tree map of a plot scan (breast-height slice, circles), as its ground truth");
  stems->add_option("scan", so->in, "Plot scan (a terrestrial laser scan)")->required();
  stems->add_option("--out", so->out, "Ground-truth file (default: the scan's sidecar)");
  stems->add_option("--slice", so->slice, "Slice above the ground, m (low,high)")->delimiter(',')->expected(2);
  stems->add_option("--seed", so->map.seed, "Seed of the circle fit");
  stems->callback([so] { runStems(*so); });
  auto checked = std::make_shared<std::vector<std::string>>();
  auto* check = sensor->add_subcommand("check", "Say whether each cloud looks like one sensor's view or a plot/map scan");
  check->add_option("clouds", *checked, "Clouds")->required();
  check->callback([checked] { runViewCheck(*checked); });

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
