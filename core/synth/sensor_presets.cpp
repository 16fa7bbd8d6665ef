#include "synth/sensor_presets.h"

#include "framework/errors.h"

namespace orchard {

namespace {

std::vector<SensorPreset> makePresets() {
  std::vector<SensorPreset> out;
  {
    // The RA-L 2018 paper's camera: stereo, so noise grows with range squared
    // and textureless patches drop out (VirtualCamera's defaults model it).
    SensorPreset p{"zed", "Stereolabs ZED (stereo, 1280×720, 90°)", {}};
    p.camera.width = 1280;
    p.camera.height = 720;
    p.camera.hfovDeg = 90;
    p.camera.maxRange = 20;
    out.push_back(p);
  }
  {
    // Active stereo: ~2 % depth error at 4 m (data sheet RMS) gives
    // sigma = 0.005 r^2; usable to about 10 m outdoors.
    SensorPreset p{"d435", "Intel RealSense D435 (active stereo, 848×480, 87°)", {}};
    p.camera.width = 848;
    p.camera.height = 480;
    p.camera.hfovDeg = 87;
    p.camera.maxRange = 10;
    p.camera.noiseCoeff = 0.005;
    p.camera.dropoutFar = 0.3;
    p.camera.dropoutBlobs = 3;
    out.push_back(p);
  }
  {
    // Time of flight, narrow field of view, binned: range to 5.46 m, noise
    // nearly flat with range (sigma under 17 mm: 0.0006 r^2 reaches it at the
    // far end), flying pixels at depth jumps but no textureless holes.
    SensorPreset p{"azure-kinect-nfov", "Azure Kinect NFOV (time of flight, 640×576, 75°)", {}};
    p.camera.width = 640;
    p.camera.height = 576;
    p.camera.hfovDeg = 75;
    p.camera.maxRange = 5.46;
    p.camera.noiseCoeff = 0.0006;
    p.camera.dropoutNear = 0.005;
    p.camera.dropoutFar = 0.05;
    p.camera.dropoutBlobs = 0;
    p.camera.correlatedNoise = 0;
    out.push_back(p);
  }
  {
    SensorPreset p{"ideal", "Ideal range camera (no noise, 1280×720, 90°)", {}};
    p.camera.noiseCoeff = 0;
    p.camera.dropoutNear = p.camera.dropoutFar = 0;
    p.camera.dropoutBlobs = 0;
    p.camera.flyingPixels = 0;
    p.camera.correlatedNoise = 0;
    out.push_back(p);
  }
  return out;
}

}  // namespace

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
