#include "framework/sweep_range.h"

#include <cmath>
#include <sstream>

#include "framework/errors.h"

namespace orchard {

SweepRange SweepRange::parse(const std::string& text) {
  SweepRange r;
  char c1 = 0, c2 = 0;
  std::istringstream in(text);
  if (!(in >> r.from >> c1 >> r.to >> c2 >> r.step) || c1 != ':' || c2 != ':' || !in.eof())
    throw ParamError("range '" + text + "' is not of the form A:B:STEP");
  if (!(r.step > 0) || r.from > r.to)
    throw ParamError("range '" + text + "': STEP must be > 0 and A <= B");
  if ((r.to - r.from) / r.step > 10000) throw ParamError("range '" + text + "' has more than 10,000 values");
  return r;
}

std::vector<double> SweepRange::values() const {
  std::vector<double> v;
  const long n = static_cast<long>(std::floor((to - from) / step + 1e-9));
  for (long i = static_cast<long>(first); i <= n; i += static_cast<long>(every)) v.push_back(from + static_cast<double>(i) * step);
  return v;
}

}  // namespace orchard
