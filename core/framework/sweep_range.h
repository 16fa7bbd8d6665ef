#pragma once
// A parameter range for sweeps, "A:B:STEP", shared by every pipeline's sweep.
#include <string>
#include <vector>

namespace orchard {

struct SweepRange {
  double from = 0, to = 0, step = 1;
  // "A:B:STEP" (STEP > 0, A <= B); throws ParamError naming the text.
  static SweepRange parse(const std::string& text);
  std::vector<double> values() const;  // A, A+STEP, ... <= B (at most 10,000)
};

}  // namespace orchard
