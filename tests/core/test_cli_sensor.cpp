// `orchardlab-cli sensor check | stems | reobserve` on a plot scan in map
// coordinates: recognised as a map, its tree map derived (never over a file
// that is there), and a view of it made with the map carried over.
#include <gtest/gtest.h>

#include <filesystem>

#include "annotation/frame_truth.h"
#include "cli_run.h"
#include "io/cloud_io.h"
#include "synth/stem_plot.h"

#ifdef ORCHARD_CLI
namespace {

orchard::testing::CliRun cli(const std::string& args) { return orchard::testing::runCli(ORCHARD_CLI, args); }

}  // namespace

TEST(CliSensor, APlotScanIsCheckedMappedAndViewedWithItsTreeMap) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(::testing::TempDir()) / "cli_sensor";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string plot = (dir / "plot.pcd").string(), view = (dir / "view.pcd").string();
  orchard::saveCloud(orchard::renderStemPlot({}), plot);

  orchard::testing::CliRun r = cli("sensor check " + plot);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("not one sensor's view"), std::string::npos) << r.output;

  r = cli("sensor stems " + plot);
  ASSERT_EQ(r.status, 0) << r.output;
  const orchard::FrameTruth map = orchard::loadFrameTruth(orchard::sidecarPathFor(plot));
  EXPECT_EQ(map.trunks.size(), orchard::StemPlotOptions{}.stems.size());
  r = cli("sensor stems " + plot);
  EXPECT_NE(r.status, 0) << "the sidecar is there: not overwritten";
  EXPECT_NE(r.output.find("exists"), std::string::npos) << r.output;

  r = cli("sensor reobserve " + plot + " --sensor d435 --pose -1,6,1.2,0,10 --above-ground --out " + view);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("trees of the map in view"), std::string::npos) << r.output;
  const orchard::FrameTruth carried = orchard::loadFrameTruth(orchard::sidecarPathFor(view));
  EXPECT_GE(carried.trunks.size(), 2u);
  EXPECT_EQ(orchard::loadCloud(view).width, 848u) << "the D435's image";
  r = cli("sensor check " + view);
  EXPECT_NE(r.output.find("one sensor's view ("), std::string::npos) << r.output;

  r = cli("sensor reobserve " + plot + " --sensor kinect-v9 --pose 0,0,1,0,0 --out " + view);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("kinect-v9"), std::string::npos) << r.output;
}
#endif
