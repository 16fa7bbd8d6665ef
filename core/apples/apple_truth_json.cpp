#include "apples/apple_truth_json.h"

#include <cmath>

#include "framework/json_fields.h"

namespace orchard::apples {

namespace {
const char* kKey = "apples";
}

void readAppleTruths(const JsonFields& root, FrameTruth& truth) {
  root.forEachObject(kKey, [&](const JsonFields& f) {
    AppleTruth a;
    a.id = f.string("id", "");
    a.kind = f.string("kind", "");
    a.centre = f.vector3("centre");
    a.centreKnown = f.boolean("centre_known", true);
    a.diameter = f.nonNegative("diameter");
    const std::string v = f.string("visibility", "unknown");
    const auto visibility = visibilityFromText(v);
    if (!visibility) f.fail("visibility", "expected \"full\", \"partial\" or \"unknown\", got \"" + v + "\"");
    a.visibility = *visibility;
    if (f.has("box")) {
      const std::vector<double> b = f.numbers("box", 4);
      if (!(b[0] <= b[2] && b[1] <= b[3])) f.fail("box", "expected [u0, v0, u1, v1] with u0 <= u1, v0 <= v1");
      a.box = ImageBox{b[0], b[1], b[2], b[3]};
    }
    truth.apples.push_back(std::move(a));
  });
}

void writeAppleTruths(const FrameTruth& truth, nlohmann::ordered_json& root, const std::string& origin) {
  auto apples = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < truth.apples.size(); ++i) {
    const AppleTruth& a = truth.apples[i];
    const bool boxOk = !a.box || (std::isfinite(a.box->u0) && std::isfinite(a.box->v0) && std::isfinite(a.box->u1) &&
                                  std::isfinite(a.box->v1));
    requireSavable(a.centre.allFinite() && std::isfinite(a.diameter) && a.diameter >= 0 && boxOk,
                   std::string(kKey) + "[" + std::to_string(i) + "]", origin);
    nlohmann::ordered_json e;
    e["id"] = a.id;
    e["kind"] = a.kind;
    e["centre"] = jsonVector3(a.centre);
    e["centre_known"] = a.centreKnown;
    e["diameter"] = a.diameter;
    e["visibility"] = visibilityText(a.visibility);
    if (a.box) e["box"] = nlohmann::ordered_json::array({a.box->u0, a.box->v0, a.box->u1, a.box->v1});
    apples.push_back(std::move(e));
  }
  root[kKey] = std::move(apples);
}

}  // namespace orchard::apples
