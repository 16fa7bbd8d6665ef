// `bag info BAG`: what a robot recording holds (topics, types, counts, time
// span), so a user can choose the --topic of a run.
#include <algorithm>
#include <iomanip>
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "framework/errors.h"
#include "io/bag/bag_frames.h"

namespace orchard::cli {
namespace {

struct BagInfoOptions {
  std::string bag;
  bool json = false;
};

void bagInfo(const BagInfoOptions& o) {
  const bag::BagSummary s = bag::summarizeBag(o.bag);
  const double seconds = s.empty ? 0 : static_cast<double>(s.lastNs - s.firstNs) * 1e-9;
  if (o.json) {
    nlohmann::json topics = nlohmann::json::array();
    for (const auto& t : s.topics) {
      nlohmann::json j = {{"topic", t.info.name}, {"type", t.info.type}, {"messages", t.info.count}};
      if (t.info.count > 0) j["first"] = bag::stampText(t.firstNs), j["last"] = bag::stampText(t.lastNs);
      topics.push_back(j);
    }
    nlohmann::json j = {{"bag", o.bag}, {"format", s.format}, {"topics", topics}, {"duration_s", seconds}};
    if (!s.empty) j["first"] = bag::stampText(s.firstNs), j["last"] = bag::stampText(s.lastNs);
    if (!s.damage.empty()) j["damage"] = s.damage;
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << o.bag << ": " << s.format << "\n";
    if (!s.empty)
      std::cout << "stamps " << bag::stampText(s.firstNs) << " to " << bag::stampText(s.lastNs) << " (" << std::fixed
                << std::setprecision(3) << seconds << " s)\n";
    std::size_t width = 5;
    for (const auto& t : s.topics) width = std::max(width, t.info.name.size());
    for (const auto& t : s.topics)
      std::cout << "  " << std::left << std::setw(static_cast<int>(width)) << t.info.name << "  " << std::setw(30)
                << t.info.type << std::right << std::setw(8) << t.info.count << " messages\n";
  }
  if (!s.damage.empty()) {
    std::cerr << "orchardlab-cli: error: " << s.damage << "\n";
    setExitCode(kExitSomeFramesFailed);
  }
}

}  // namespace

void addBagCommands(CLI::App& app) {
  auto* bag = app.add_subcommand("bag", "Robot recordings (ROS 1 .bag, ROS 2 sqlite3 bags)");
  bag->require_subcommand(1);
  auto io = std::make_shared<BagInfoOptions>();
  auto* info = bag->add_subcommand("info", "Topics, types, message counts and time span of a bag");
  info->add_option("bag", io->bag, "A .bag, a ROS 2 bag folder (metadata.yaml) or a .db3")->required();
  info->add_flag("--json", io->json, "As JSON");
  info->callback([io] { bagInfo(*io); });
}

}  // namespace orchard::cli
