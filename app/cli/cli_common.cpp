#include "cli_common.h"

#include <algorithm>
#include <filesystem>
#include <iostream>

#include "framework/atomic_file.h"
#include "annotation/frame_truth.h"
#include "framework/builtin_presets.h"
#include "framework/errors.h"
#include "io/bag/bag_frames.h"
#include "registry/pipelines.h"

namespace orchard::cli {

void ParamOptions::add(CLI::App& cmd) {
  cmd.add_option("--preset", presets, "Preset JSON file or built-in name (e.g. paper); repeatable");
  cmd.add_option("--set", assignments, "Override one parameter: key=value (see `params`); repeatable");
  cmd.add_option("--seed", seed, "Seed of every random choice (same as --set seed=N)");
}

ParamSet ParamOptions::build(const ParamSet& defaults, const std::string& pipeline, bool lenient) const {
  ParamSet p = defaults;
  for (const auto& preset : presets) {
    try {
      applyPreset(p, pipeline, preset);
    } catch (const ParamError&) {
      if (!lenient) throw;
    }
  }
  for (const auto& kv : assignments)
    if (!lenient || p.has(kv.substr(0, kv.find('=')))) p.setAssignment(kv);
  if (seed.empty()) return p;
  if (!p.has("seed")) {
    if (lenient) return p;
    throw ParamError("--seed: the " + pipeline + " pipeline makes no random choice (it has no seed parameter)");
  }
  try {
    p.setText("seed", seed);  // a decimal whole number in the parameter's range, or an error
  } catch (const ParamError& e) {
    throw ParamError(std::string("--seed: ") + e.what());
  }
  return p;
}

void BagOptions::add(CLI::App& cmd) {
  cmd.add_option("--topic", topic, "A bag's topic whose messages are the frames (PointCloud2, Image, CompressedImage)");
  cmd.add_option("--depth-topic", depthTopic, "A bag's depth image topic, paired with --topic by stamp (RGB-D)");
  cmd.add_option("--right-topic", rightTopic, "A bag's right image topic, paired with --topic by stamp (stereo)");
  cmd.add_option("--every", every, "Every N-th message of a bag's topic")->check(CLI::Range(1, 1000000000));
  cmd.add_option("--from", from, "Start at this many seconds after the topic's first message")->check(CLI::Range(0.0, 1e9));
  cmd.add_option("--to", to, "End at this many seconds after the topic's first message")->check(CLI::Range(0.0, 1e9));
  cmd.add_option("--pair-tolerance", tolerance, "Pairing: stamps at most this far apart, s (default 0.02)")
      ->check(CLI::Range(0.0, 10.0));
}

std::vector<std::string> BagOptions::expand(const std::vector<std::string>& args) const {
  std::vector<std::string> out;
  bool anyBag = false;
  for (const std::string& a : args) {
    if (!bag::isBagPath(a)) {
      out.push_back(a);
      continue;
    }
    anyBag = true;
    if (!depthTopic.empty() && !rightTopic.empty()) throw Error("give --depth-topic or --right-topic, not both");
    if (topic.empty()) {
      std::string list;
      for (const bag::TopicInfo& t : bag::openBag(a)->topics())
        list += (list.empty() ? "" : ", ") + t.name + " (" + t.type + ", " + std::to_string(t.count) + ")";
      throw Error(a + ": a recording; give --topic (its topics: " + (list.empty() ? "none" : list) + ")");
    }
    if (from >= 0 && to >= 0 && to < from) throw Error("--to " + std::to_string(to) + " is before --from");
    bag::BagSelection s{topic, depthTopic.empty() ? rightTopic : depthTopic, every, from, to, tolerance};
    const bag::BagFrames frames = bag::selectBagFrames(a, s);
    if (frames.frames.empty()) throw Error(a + ": no message of " + topic + " is a frame (check --from, --to, the pair topic)");
    if (!s.pairTopic.empty() && frames.unmatched > 0)
      std::cerr << "orchardlab-cli: " << a << ": " << frames.unmatched << " messages of " << topic << " and "
                << s.pairTopic << " had no partner within " << tolerance << " s and were dropped\n";
    if (!frames.damage.empty()) {
      std::cerr << "orchardlab-cli: error: " << frames.damage << "\n";
      setExitCode(kExitSomeFramesFailed);
    }
    out.insert(out.end(), frames.frames.begin(), frames.frames.end());
  }
  if (!anyBag && (!topic.empty() || !depthTopic.empty() || !rightTopic.empty()))
    throw Error("--topic, --depth-topic and --right-topic select a bag's messages, and no bag is given");
  return out;
}

namespace {
int gExitCode = 0;
}

void setExitCode(int code) { gExitCode = code; }
int exitCode() { return gExitCode; }

void reportFailedFrames(const BatchResult& result, std::size_t requested) {
  const int failed = result.failed();
  if (failed == 0) return;
  if (requested == 1) {  // a single frame: its error is the command's
    for (const auto& f : result.frames)
      if (!f.error.empty()) throw Error(f.error);
  }
  for (const auto& f : result.frames)
    if (!f.error.empty()) std::cerr << "orchardlab-cli: error: " << f.error << "\n";
  std::cerr << "orchardlab-cli: " << failed << " of " << requested
            << " frames failed; the others ran (--fail-fast stops at the first)\n";
  setExitCode(kExitSomeFramesFailed);
}

void writeOutput(const std::string& path, const std::string& text) {
  std::cout.flush();  // what the command printed before comes first
  writeFileAtomically(path, text);  // "-" and /dev/stdout: straight to stdout, checked
}

// The pipeline a command runs: --pipeline, else the dataset file's own (a
// dataset JSON, or the one in a folder), else the first that reads the
// folder's files or the frames given.
const PipelineInterface& pipelineForInputs(const std::vector<std::string>& args, const std::string& flag) {
  if (!flag.empty()) return pipelineById(flag);

  namespace fs = std::filesystem;
  std::error_code ec;
  if (args.size() == 1) {
    fs::path file(args[0]);
    if (fs::is_directory(file, ec)) {
      if (fs::exists(file / kDatasetFileName, ec)) return pipelineById(loadDataset((file / kDatasetFileName).string()).pipeline);
      for (const PipelineInterface* p : pipelines())
        for (const auto& e : fs::directory_iterator(file, ec))
          if (e.is_regular_file(ec) && p->acceptsFrame(e.path().string())) return *p;
      return *pipelines().front();  // scanning reports the empty folder
    }
    if (file.extension() == ".json" && fs::exists(file, ec)) return pipelineById(loadDataset(file.string()).pipeline);
  }
  return pipelineForFrames(args);
}

Dataset datasetFromArgs(const std::vector<std::string>& args, const std::vector<std::string>& truths,
                        const std::string& pipeline) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (args.size() == 1 && !bag::isBagPath(args[0]) && (fs::is_directory(args[0], ec) || extensionOf(args[0]) == "json")) {
    if (!truths.empty()) throw Error("--gt cannot be combined with a dataset (" + args[0] + "): its file lists the ground truth");
    return openDataset(args[0], pipeline);
  }
  if (!truths.empty() && truths.size() != args.size())
    throw Error("--gt is given " + std::to_string(truths.size()) + " times for " + std::to_string(args.size()) +
                " frames; give one per frame, in order");
  Dataset d;
  d.path = "command line";
  d.pipeline = pipeline;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (!truths.empty() && !fs::exists(truths[i], ec)) throw IoError(truths[i], "no such ground-truth file");
    d.frames.push_back({args[i], truths.empty() ? sidecarPathFor(args[i]) : truths[i]});
  }
  return d;
}

std::string extensionOf(const std::string& path) {
  const auto dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

}  // namespace orchard::cli
