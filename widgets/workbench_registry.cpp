// The pipelines the workbench window offers (this file also gives moc the
// interface). A new pipeline adds its
// workbench here; the window itself does not change.
#include "apples/apple_workbench.h"
#include "convex/convex_workbench.h"
#include "stereo/stereo_workbench.h"
#include "stereo_trunks/chain_workbench.h"
#include "trunks/trunk_workbench.h"
#include "common/workbench.h"

namespace orchard::gui {

std::vector<std::unique_ptr<PipelineWorkbench>> makeWorkbenches() {
  std::vector<std::unique_ptr<PipelineWorkbench>> out;
  out.push_back(std::make_unique<TrunkWorkbench>());
  out.push_back(std::make_unique<StereoWorkbench>());
  out.push_back(std::make_unique<ChainWorkbench>());
  out.push_back(std::make_unique<AppleWorkbench>());
  out.push_back(std::make_unique<ConvexWorkbench>());
  return out;
}

}  // namespace orchard::gui
