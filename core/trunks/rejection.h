#pragma once
// Names for the tests of stage 6 a candidate failed (TrunkDetection::
// rejectedBy): keys for the results file, words for the table and tooltips.
#include <cstdint>
#include <string>
#include <vector>

#include "trunks/trunk_types.h"

namespace orchard::trunks {

struct RejectionName {
  Rejection bit;
  const char* key;    // results file: "rejected_by": ["score", ...]
  const char* label;  // what the views say
};

// Every test, in the order stage 6 asks them.
const std::vector<RejectionName>& rejectionNames();
std::vector<std::string> rejectionKeys(std::uint8_t rejectedBy);
// The labels joined by "; " ("" when accepted).
std::string rejectionText(std::uint8_t rejectedBy);

}  // namespace orchard::trunks
