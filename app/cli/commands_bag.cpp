// `bag info BAG`: what a robot recording holds (topics, types, counts, time
// span), so a user can choose the --topic of a run.
#include <algorithm>
#include <iomanip>
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "framework/errors.h"
#include "io/bag/bag_reader.h"

namespace orchard::cli {
namespace {

struct BagInfoOptions {
  std::string bag;
  bool json = false;
};

void bagInfo(const BagInfoOptions& o) {
  const auto bag = bag::openBag(o.bag);
  std::int64_t first = 0, last = 0;
  bool any = false;
  nlohmann::json topics = nlohmann::json::array();
  for (const bag::TopicInfo& t : bag->topics()) {
    std::int64_t tFirst = 0, tLast = 0;
    bool tAny = false;
    for (const bag::MessageRef& m : bag->messages(t.name)) {
      if (!tAny || m.stampNs < tFirst) tFirst = m.stampNs;
      if (!tAny || m.stampNs > tLast) tLast = m.stampNs;
      tAny = true;
    }
    if (tAny) {
      first = any ? std::min(first, tFirst) : tFirst;
      last = any ? std::max(last, tLast) : tLast;
      any = true;
    }
    nlohmann::json j = {{"topic", t.name}, {"type", t.type}, {"messages", t.count}};
    if (tAny) j["first"] = bag::stampText(tFirst), j["last"] = bag::stampText(tLast);
    topics.push_back(j);
  }
  const double seconds = any ? static_cast<double>(last - first) * 1e-9 : 0;
  if (o.json) {
    nlohmann::json j = {{"bag", o.bag}, {"format", bag->format()}, {"topics", topics}, {"duration_s", seconds}};
    if (any) j["first"] = bag::stampText(first), j["last"] = bag::stampText(last);
    if (!bag->damage().empty()) j["damage"] = bag->damage();
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << o.bag << ": " << bag->format() << "\n";
    if (any)
      std::cout << "stamps " << bag::stampText(first) << " to " << bag::stampText(last) << " (" << std::fixed
                << std::setprecision(3) << seconds << " s)\n";
    std::size_t width = 5;
    for (const auto& t : topics) width = std::max(width, t["topic"].get<std::string>().size());
    for (const auto& t : topics)
      std::cout << "  " << std::left << std::setw(static_cast<int>(width)) << t["topic"].get<std::string>() << "  "
                << std::setw(30) << t["type"].get<std::string>() << std::right << std::setw(8)
                << t["messages"].get<std::size_t>() << " messages\n";
  }
  if (!bag->damage().empty()) {
    std::cerr << "orchardlab-cli: error: " << bag->damage() << "\n";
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
