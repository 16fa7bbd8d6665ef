#pragma once
// The cameras researchers carry, as virtual sensors: image size, field of
// view, range and a noise model close to each one's data sheet. They drive
// `orchardlab-cli synth orchard --sensor ID`, `sensor reobserve --sensor ID`
// and the GUI's "view it as a sensor".
#include <string>
#include <vector>

#include "synth/orchard_scene.h"

namespace orchard {

struct SensorPreset {
  std::string id;     // "zed", "d435", "azure-kinect-nfov", "vlp16", "ideal"
  std::string label;  // for menus: "Stereolabs ZED (1280×720, 90°)"
  VirtualCamera camera;
};

// The camera without noise, dropouts, holes or flying pixels: an ideal range
// camera of the same size and field of view.
VirtualCamera withoutArtefacts(VirtualCamera camera);

// In menu order; the first is the ZED of the RA-L 2018 paper.
const std::vector<SensorPreset>& sensorPresets();
// Throws orchard::Error naming the id and the known ones.
const SensorPreset& sensorPreset(const std::string& id);
std::string sensorPresetIds();  // "zed, d435, ..." for help texts

}  // namespace orchard
