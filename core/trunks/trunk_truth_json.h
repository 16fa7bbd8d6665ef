#pragma once
// The trunk pipeline's part of the ground-truth sidecar: "trunks": [{"x", "y",
// "diameter", "visible"}] in the ground frame (annotation/frame_truth.h).
#include <nlohmann/json.hpp>
#include <string>

#include "annotation/frame_truth.h"

namespace orchard {
class JsonFields;
}

namespace orchard::trunks {

void readTrunkTruths(const JsonFields& root, long long schemaVersion, FrameTruth& truth);
void writeTrunkTruths(const FrameTruth& truth, nlohmann::ordered_json& root, const std::string& origin);

}  // namespace orchard::trunks
