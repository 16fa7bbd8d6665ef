#include "trunks/trunk_scenes.h"

#include <utility>

#include "annotation/frame_truth.h"
#include "framework/cloud.h"
#include "framework/param_bindings.h"
#include "io/cloud_io.h"
#include "framework/errors.h"
#include "synth/orchard_scene.h"
#include "synth/sensor_presets.h"
#include "synth/stereo_orchard.h"

namespace orchard::trunks {
namespace {

// The scene's options as the command line sets them (flat: bindings name
// members of one struct), turned into OrchardSceneOptions by sceneOptions().
struct OrchardFlags {
  int layout = 0;  // index into orchardLayoutNames()
  int sensor = 0;  // index into sensorPresets(): the ZED first
  int stereoRig = 0;  // index into stereoRigNames(), for --stereo
  std::uint64_t seed = 1;
  bool optical = false;
  double yaw = 0, pitch = 10, height = 1.0, lateral = 0, slope = 2;
  // 0 (noise: -1): the sensor's own, so --sensor alone sets the whole camera
  // and an explicit flag still wins over it.
  double noise = -1;
  int grass = 6, obstacles = 3, width = 0, heightPx = 0;

  static std::vector<std::string> sensorIds() {
    std::vector<std::string> ids;
    for (const SensorPreset& p : sensorPresets()) ids.push_back(p.id);
    return ids;
  }

  static std::vector<std::string> stereoRigNames() { return {"zed", "home-built"}; }

  static const ParamBindings<OrchardFlags>& bindings() {
    const OrchardSceneOptions d;
    static const auto b =
        ParamBindings<OrchardFlags>()
            .add(&OrchardFlags::layout, ParamSpec::choice("preset", "Layout", orchardLayoutNames(), 0,
                                                          "Table I layout: plum, walnut or almond, winter or spring"))
            .add(&OrchardFlags::sensor,
                 ParamSpec::choice("sensor", "Sensor", sensorIds(), 0,
                                   "Virtual sensor: its image size, field of view, range and noise"))
            .add(&OrchardFlags::stereoRig,
                 ParamSpec::choice("stereo_rig", "Stereo rig", stereoRigNames(), 0,
                                   "With --stereo: the ZED's rectified 12 cm pair, or a home-built 20 cm rig "
                                   "misaligned by tenths of a degree (its calibration rectifies it)"))
            .add(&OrchardFlags::seed, ParamSpec::integer("seed", "Seed", 1, 0, 2147483647, "", "Same seed, same scene"))
            .add(&OrchardFlags::optical,
                 ParamSpec::boolean("optical", "Optical axes", false,
                                    "Write camera-optical axes (x right, y down, z forward)"))
            .add(&OrchardFlags::yaw, ParamSpec::real("yaw", "Heading", d.cameraYawDeg, -180, 180, 1, "deg",
                                                     "Camera heading relative to the rows"))
            .add(&OrchardFlags::pitch, ParamSpec::real("pitch", "Pitch", d.cameraPitchDeg, -90, 90, 1, "deg",
                                                       "Camera downward pitch"))
            .add(&OrchardFlags::height, ParamSpec::real("height", "Height", d.cameraHeight, 0.2, 10, 0.05, "m",
                                                        "Camera height above ground"))
            .add(&OrchardFlags::lateral, ParamSpec::real("lateral", "Lateral offset", d.cameraLateral, -50, 50, 0.1,
                                                         "m", "Camera offset from the centre line between rows"))
            .add(&OrchardFlags::slope, ParamSpec::real("slope", "Slope", d.slopeDeg, -45, 45, 0.5, "deg", "Ground slope"))
            .add(&OrchardFlags::grass, ParamSpec::integer("grass", "Grass patches", d.grassPatches, 0, 1000, "",
                                                          "Patches of tall grass"))
            .add(&OrchardFlags::obstacles, ParamSpec::integer("obstacles", "Obstacles", d.obstacles, 0, 1000, "",
                                                              "Non-tree obstacles"))
            .add(&OrchardFlags::width, ParamSpec::integer("width", "Image width", 0, 0, 8192, "px",
                                                          "Image width (0: the sensor's; else at least 16)"))
            .add(&OrchardFlags::heightPx, ParamSpec::integer("height_px", "Image height", 0, 0, 8192, "px",
                                                             "Image height (0: the sensor's; else at least 16)"))
            .add(&OrchardFlags::noise, ParamSpec::real("noise", "Depth noise", -1, -1, 1, 0.001, "m",
                                                       "sigma = noise * range^2 (-1: the sensor's)"));
    return b;
  }
};

// A size under 16 px leaves too few rays to see a tree: refused, naming the key.
int imageSize(const char* key, int value, int sensors) {
  if (value == 0) return sensors;
  if (value < 16) throw ParamError(std::string(key) + ": " + std::to_string(value) + " px is too small (0 for the sensor's, or 16 to 8192)");
  return value;
}

OrchardSceneOptions sceneOptions(const OrchardFlags& f) {
  OrchardSceneOptions o;
  o.camera = sensorPresets().at(static_cast<std::size_t>(f.sensor)).camera;
  o.layout = orchardLayout(orchardLayoutNames().at(static_cast<std::size_t>(f.layout)));
  o.seed = f.seed;
  o.camera.opticalFrame = f.optical;
  o.cameraYawDeg = f.yaw;
  o.cameraPitchDeg = f.pitch;
  o.cameraHeight = f.height;
  o.cameraLateral = f.lateral;
  o.slopeDeg = f.slope;
  o.grassPatches = f.grass;
  o.obstacles = f.obstacles;
  o.camera.width = imageSize("width", f.width, o.camera.width);
  o.camera.height = imageSize("height_px", f.heightPx, o.camera.height);
  if (f.noise >= 0) o.camera.noiseCoeff = f.noise;
  return o;
}

}  // namespace

SceneWriter orchardSceneWriter() {
  SceneWriter w;
  w.name = "orchard";
  w.help = "Render an orchard seen by a virtual sensor (--sensor; the ZED stereo camera of the RA-L 2018 paper by default)";
  w.outHelp = "Cloud to write (.pcd .ply .xyz .las); --gt names the ground-truth JSON";
  w.options = OrchardFlags::bindings().specs();
  w.files = {{"stereo", "Folder for the stereo pair the sensor's images would be (left/right PNG, calib.yml, exact "
                        "disparity and depth PFM, trunk masks, left.truth.json); see --stereo-rig"}};
  w.write = [](const ParamSet& options, const SceneFiles& files) {
    const std::string &out = files.out, &truth = files.truth;
    const OrchardFlags flags = OrchardFlags::bindings().read(options);
    const auto stereo = files.extra.find("stereo");
    std::string pair;
    SyntheticFrame frame;
    if (stereo != files.extra.end() && !stereo->second.empty()) {
      StereoOrchardFrame s =
          renderStereoOrchard(sceneOptions(flags), flags.stereoRig == 0 ? StereoRig::zed() : StereoRig::homeBuilt());
      pair = "; stereo pair " + writeStereoOrchard(s, stereo->second);
      frame = std::move(s.scene);
    } else {
      frame = renderOrchard(sceneOptions(flags));
    }
    saveCloud(frame.cloud, out);
    if (!truth.empty()) saveFrameTruth(frame.truth, truth);
    int visible = 0;
    for (const auto& t : frame.truth.trunks) visible += t.visible;
    return out + ": " + std::to_string(frame.cloud.countFinite()) + " points; " + std::to_string(visible) +
           " visible trunks of " + std::to_string(frame.truth.trunks.size()) + pair;
  };
  return w;
}

}  // namespace orchard::trunks
