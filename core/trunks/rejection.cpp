#include "trunks/rejection.h"

namespace orchard::trunks {

const std::vector<RejectionName>& rejectionNames() {
  static const std::vector<RejectionName> names = {
      {kRejectedScore, "score", "S_O at or below T_O"},
      {kRejectedNoTrunk, "no_trunk", "no bare trunk in its shadow"},
      {kRejectedThin, "too_thin", "thinner than min_diameter"},
      {kRejectedThick, "too_thick", "thicker than max_diameter"},
      {kRejectedNothingAbove, "nothing_above", "nothing stands over the trunk zone (trunk_rise)"},
  };
  return names;
}

std::vector<std::string> rejectionKeys(std::uint8_t rejectedBy) {
  std::vector<std::string> keys;
  for (const auto& n : rejectionNames())
    if (rejectedBy & n.bit) keys.emplace_back(n.key);
  return keys;
}

std::string rejectionText(std::uint8_t rejectedBy) {
  std::string text;
  for (const auto& n : rejectionNames())
    if (rejectedBy & n.bit) text += (text.empty() ? "" : "; ") + std::string(n.label);
  return text;
}

}  // namespace orchard::trunks
