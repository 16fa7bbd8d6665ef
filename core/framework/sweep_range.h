#pragma once
// A parameter range for sweeps, "A:B:STEP", shared by every pipeline's sweep.
#include <cstddef>
#include <string>
#include <vector>

namespace orchard {

struct SweepRange {
  double from = 0, to = 0, step = 1;
  // One shard of the sweep (`sweep --shard FIRST/EVERY`): every EVERY-th
  // value from the FIRST-th, so that tasks 0..EVERY-1 cover the range once.
  std::size_t first = 0, every = 1;
  // "A:B:STEP" (STEP > 0, A <= B); throws ParamError naming the text.
  static SweepRange parse(const std::string& text);
  std::vector<double> values() const;  // A, A+STEP, ... <= B (at most 10,000), of the shard
};

}  // namespace orchard
