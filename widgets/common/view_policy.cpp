#include "common/view_policy.h"

namespace orchard::gui {

namespace {
bool keep = false;
}

bool keepViewsAcrossFrames() { return keep; }

void setKeepViewsAcrossFrames(bool k) { keep = k; }

}  // namespace orchard::gui
