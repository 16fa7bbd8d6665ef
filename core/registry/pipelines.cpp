#include "registry/pipelines.h"

#include "apples/apple_interface.h"
#include "convex/convex_interface.h"
#include "framework/errors.h"
#include "stereo/stereo_interface.h"
#include "stereo_trunks/stereo_trunks_interface.h"
#include "trunks/trunk_interface.h"

namespace orchard {
namespace {

std::vector<std::unique_ptr<PipelineInterface>>& registry() {
  // The built-in pipelines: one line each.
  static std::vector<std::unique_ptr<PipelineInterface>> all = [] {
    std::vector<std::unique_ptr<PipelineInterface>> v;
    v.push_back(trunks::makeTrunkPipelineInterface());
    // Before apples: a stereo pair's first image follows a naming rule, while
    // the apple pipeline takes any colour image, so inferring the pipeline
    // from the files must ask the stereo one first.
    v.push_back(stereo::makeStereoPipelineInterface());
    // After stereo: it reads the same pairs and is asked for by name.
    v.push_back(stereo_trunks::makeStereoTrunksPipelineInterface());
    v.push_back(apples::makeApplePipelineInterface());
    // Last: it reads any image or organized cloud, so the others, whose
    // inputs are narrower, are asked first.
    v.push_back(convex::makeConvexPipelineInterface());
    return v;
  }();
  return all;
}

}  // namespace

std::vector<const PipelineInterface*> pipelines() {
  std::vector<const PipelineInterface*> out;
  for (const auto& p : registry()) out.push_back(p.get());
  return out;
}

const PipelineInterface* findPipeline(const std::string& id) {
  for (const auto& p : registry())
    if (p->id() == id) return p.get();
  return nullptr;
}

std::string pipelineIds() {
  std::string out;
  for (const auto& p : registry()) out += (out.empty() ? "" : ", ") + p->id();
  return out;
}

const PipelineInterface& pipelineById(const std::string& id) {
  if (const PipelineInterface* p = findPipeline(id)) return *p;
  throw Error("unknown pipeline \"" + id + "\" (known: " + pipelineIds() + ")");
}

const PipelineInterface& pipelineForFrames(const std::vector<std::string>& frames) {
  for (const auto& p : registry()) {
    bool all = !frames.empty();
    for (const auto& f : frames) all = all && p->accepts(f);
    if (all) return *p;
  }
  const std::string what = frames.size() == 1 ? frames.front() : std::to_string(frames.size()) + " inputs";
  throw Error(what + ": no pipeline reads these inputs (known: " + pipelineIds() + ")");
}

void registerPipeline(std::unique_ptr<PipelineInterface> pipeline) {
  if (findPipeline(pipeline->id())) throw Error("a pipeline \"" + pipeline->id() + "\" is registered already");
  registry().push_back(std::move(pipeline));
}

}  // namespace orchard
