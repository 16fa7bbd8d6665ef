#include "synth/sensor_presets.h"

#include "framework/errors.h"

namespace orchard {

namespace {

VirtualCamera pinhole(int width, int height, double hfovDeg, double maxRange) {
  VirtualCamera c;
  c.width = width;
  c.height = height;
  c.hfovDeg = hfovDeg;
  c.maxRange = maxRange;
  return c;
}

std::vector<SensorPreset> makePresets() {
  std::vector<SensorPreset> out;
  // The RA-L 2018 paper's camera: stereo, so noise grows with range squared
  // and textureless patches drop out (VirtualCamera's defaults model it).
  out.push_back({"zed", "Stereolabs ZED (stereo, 1280×720, 90°)", pinhole(1280, 720, 90, 20)});
  // Active stereo: ~2 % depth error at 4 m (data sheet RMS) gives
  // sigma = 0.005 r^2; usable to about 10 m outdoors.
  VirtualCamera d435 = pinhole(848, 480, 87, 10);
  d435.noiseCoeff = 0.005;
  d435.dropoutFar = 0.3;
  d435.dropoutBlobs = 3;
  out.push_back({"d435", "Intel RealSense D435 (active stereo, 848×480, 87°)", d435});
  // Time of flight, narrow field of view, binned: range to 5.46 m, noise
  // nearly flat with range (sigma under 17 mm: 0.0006 r^2 reaches it at the
  // far end), flying pixels at depth jumps but no textureless holes.
  VirtualCamera kinect = pinhole(640, 576, 75, 5.46);
  kinect.noiseCoeff = 0.0006;
  kinect.dropoutNear = 0.005;
  kinect.dropoutFar = 0.05;
  kinect.dropoutBlobs = 0;
  kinect.correlatedNoise = 0;
  out.push_back({"azure-kinect-nfov", "Azure Kinect NFOV (time of flight, 640×576, 75°)", kinect});
  // A 16-beam spinning LiDAR (Velodyne VLP-16 / Puck): beams every 2 degrees
  // from -15 to +15, 0.2 degree azimuth steps at 10 Hz, 100 m range, +-3 cm
  // typical accuracy (sigma 0.015 m, flat with range), a few lost returns on
  // dark or grazing surfaces, mixed returns at depth jumps; no stereo holes.
  VirtualCamera vlp;
  vlp.spinning = true;
  vlp.width = 1800;
  vlp.height = 16;
  vlp.hfovDeg = 360;
  vlp.beamLowDeg = -15;
  vlp.beamHighDeg = 15;
  vlp.maxRange = 100;
  vlp.noiseCoeff = 0;
  vlp.noiseFloor = 0.015;
  vlp.dropoutNear = 0.01;
  vlp.dropoutFar = 0.1;
  vlp.dropoutBlobs = 0;
  vlp.flyingPixels = 0.1;
  vlp.correlatedNoise = 0;
  out.push_back({"vlp16", "Velodyne VLP-16 (spinning LiDAR, 16 beams ±15°, 360° at 0.2°)", vlp});
  out.push_back({"ideal", "Ideal range camera (no noise, 1280×720, 90°)", withoutArtefacts({})});
  return out;
}

}  // namespace

VirtualCamera withoutArtefacts(VirtualCamera c) {
  c.noiseCoeff = 0;
  c.noiseFloor = 0;
  c.dropoutNear = c.dropoutFar = 0;
  c.dropoutBlobs = 0;
  c.flyingPixels = 0;
  c.correlatedNoise = 0;
  return c;
}

const std::vector<SensorPreset>& sensorPresets() {
  static const std::vector<SensorPreset> presets = makePresets();
  return presets;
}

std::string sensorPresetIds() {
  std::string ids;
  for (const auto& p : sensorPresets()) ids += (ids.empty() ? "" : ", ") + p.id;
  return ids;
}

const SensorPreset& sensorPreset(const std::string& id) {
  for (const auto& p : sensorPresets())
    if (p.id == id) return p;
  throw Error("sensor '" + id + "': unknown (known: " + sensorPresetIds() + ")");
}

}  // namespace orchard
