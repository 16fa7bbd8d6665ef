#pragma once
// What the views say about a rejected detection: the tests of stage 6 it
// failed (core's trunks/rejection.h), with the share over the trunk zone
// beside trunk_rise's threshold, which is not a slider.
#include <QString>

#include "trunks/rejection.h"
#include "trunks/trunk_rise.h"
#include "trunks/trunk_types.h"

namespace orchard::gui {

inline QString rejectionDetail(const orchard::trunks::TrunkDetection& d) {
  QString why = QString::fromStdString(orchard::trunks::rejectionText(d.rejectedBy));
  if (d.rejectedBy & orchard::trunks::kRejectedNothingAbove)
    why += QStringLiteral(" (%1 of its zone points over it, %2 needed)")
               .arg(d.riseShare, 0, 'f', 2)
               .arg(orchard::trunks::kMinRiseShare, 0, 'f', 2);
  return why;
}

// A tooltip's last line: "\nrejected: ..." ("" when accepted).
inline QString rejectionLine(const orchard::trunks::TrunkDetection& d) {
  return d.rejectedBy ? QStringLiteral("\nrejected: ") + rejectionDetail(d) : QString();
}

}  // namespace orchard::gui
