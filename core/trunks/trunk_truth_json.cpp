#include "trunks/trunk_truth_json.h"

#include <cmath>

#include "framework/json_fields.h"

namespace orchard::trunks {

namespace {
const char* kKey = "trunks";
}

void readTrunkTruths(const JsonFields& root, long long schemaVersion, FrameTruth& truth) {
  // Schema 1 files were trunk files: the list had to be there.
  if (schemaVersion == 1 && !root.has(kKey)) root.fail(kKey, "missing");
  root.forEachObject(kKey, [&](const JsonFields& f) {
    TrunkTruth t;
    t.x = f.number("x");
    t.y = f.number("y");
    t.diameter = f.nonNegative("diameter");
    // Older annotations carry no "visible": every listed trunk was meant to be seen.
    t.visible = f.boolean("visible", true);
    truth.trunks.push_back(t);
  });
}

void writeTrunkTruths(const FrameTruth& truth, nlohmann::ordered_json& root, const std::string& origin) {
  auto trunks = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < truth.trunks.size(); ++i) {
    const TrunkTruth& t = truth.trunks[i];
    // Refuse what the loader would reject (nlohmann writes NaN as null): a
    // saved annotation must always load back.
    requireSavable(std::isfinite(t.x) && std::isfinite(t.y) && std::isfinite(t.diameter) && t.diameter >= 0,
                   std::string(kKey) + "[" + std::to_string(i) + "]", origin);
    trunks.push_back({{"x", t.x}, {"y", t.y}, {"diameter", t.diameter}, {"visible", t.visible}});
  }
  root[kKey] = std::move(trunks);
}

}  // namespace orchard::trunks
