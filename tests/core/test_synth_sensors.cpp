// `synth orchard --sensor ID`: the synthetic orchard seen by each virtual
// sensor preset (synth/sensor_presets.h), with explicit flags still winning
// over the preset's camera and bad values refused naming the key.
#include <gtest/gtest.h>

#include <string>

#include "cli_run.h"
#include "io/cloud_io.h"
#include "synth/sensor_presets.h"

#ifdef ORCHARD_CLI
namespace {

using orchard::testing::CliRun;
CliRun cli(const std::string& args) { return orchard::testing::runCli(ORCHARD_CLI, args); }
std::string tmp(const std::string& name) { return ::testing::TempDir() + "/synth_sensor_" + name; }

}  // namespace

TEST(SynthSensors, EachPresetSetsTheCloudsGrid) {
  for (const orchard::SensorPreset& p : orchard::sensorPresets()) {
    if (p.camera.width * p.camera.height > 848 * 576) continue;  // the 1280x720 ones: the default's tests
    const std::string out = tmp(p.id + ".pcd");
    const CliRun r = cli("synth orchard --sensor " + p.id + " --seed 3 --out " + out);
    ASSERT_EQ(r.status, 0) << p.id << ": " << r.output;
    const orchard::PointCloud c = orchard::loadCloud(out);
    EXPECT_EQ(c.width, static_cast<std::uint32_t>(p.camera.width)) << p.id;
    EXPECT_EQ(c.height, static_cast<std::uint32_t>(p.camera.height)) << p.id;
    // Nothing beyond the sensor's range (plus its noise).
    for (const auto& q : c.points) {
      if (q.allFinite()) {
        ASSERT_LT(q.norm(), p.camera.maxRange * 1.2) << p.id;
      }
    }
  }
}

TEST(SynthSensors, AnExplicitSizeWinsOverThePresetsAndTheDefaultIsTheZed) {
  std::string out = tmp("kinect_320.pcd");
  CliRun r = cli("synth orchard --sensor azure-kinect-nfov --width 320 --seed 3 --out " + out);
  ASSERT_EQ(r.status, 0) << r.output;
  orchard::PointCloud c = orchard::loadCloud(out);
  EXPECT_EQ(c.width, 320u);
  EXPECT_EQ(c.height, 576u);
  out = tmp("default.pcd");
  r = cli("synth orchard --width 320 --height-px 180 --seed 3 --out " + out);
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string zed = tmp("zed.pcd");
  r = cli("synth orchard --sensor zed --width 320 --height-px 180 --seed 3 --out " + zed);
  ASSERT_EQ(r.status, 0) << r.output;
  const orchard::PointCloud a = orchard::loadCloud(out), b = orchard::loadCloud(zed);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const bool fa = a.points[i].allFinite(), fb = b.points[i].allFinite();
    ASSERT_EQ(fa, fb) << i;
    if (fa) {
      ASSERT_TRUE(a.points[i] == b.points[i]) << i;
    }
  }
}

TEST(SynthSensors, AnUnknownSensorOrATinyImageIsRefusedNamingTheKey) {
  CliRun r = cli("synth orchard --sensor kinect-v9 --out " + tmp("bad.pcd"));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("sensor"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("d435"), std::string::npos) << r.output;  // the known ones are named
  r = cli("synth orchard --width 8 --out " + tmp("tiny.pcd"));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("width: 8 px"), std::string::npos) << r.output;
  // A LiDAR has no stereo pair to write.
  r = cli("synth orchard --sensor vlp16 --out " + tmp("lidar.pcd") + " --stereo " + tmp("lidar_pair"));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("spinning LiDAR"), std::string::npos) << r.output;
}
#endif
