#pragma once
// The apple pipeline's part of the ground-truth sidecar: "apples": [{"id",
// "kind", "centre", "centre_known", "diameter", "visibility", "box"}] in the
// camera frame (annotation/frame_truth.h).
#include <nlohmann/json.hpp>
#include <string>

#include "annotation/frame_truth.h"

namespace orchard {
class JsonFields;
}

namespace orchard::apples {

void readAppleTruths(const JsonFields& root, FrameTruth& truth);
void writeAppleTruths(const FrameTruth& truth, nlohmann::ordered_json& root, const std::string& origin);

}  // namespace orchard::apples
