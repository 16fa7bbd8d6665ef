#pragma once
// Stage 5: concavity detection by "coin dropping", the paper's Algorithms 1-4.
#include <cstdint>
#include <vector>

#include "framework/cancel.h"
#include "framework/param_bindings.h"
#include "framework/params.h"
#include "trunks/trunk_types.h"

namespace orchard::trunks {

struct ConcavityParams {
  std::uint64_t seed = 1;
  // Coins started in I_i for each final coin of I_{i-1}. The paper starts one;
  // a few more make the fine search robust to a coin that lands in a side
  // pocket of the bottom (see exploreCoin).
  int coinsPerFinal = 3;
  // Coins dropped from each column of I_1's top row. The paper drops one; a
  // coin explores at random and, where a trunk's shadow joins a wide empty
  // area open to the border, a single coin is often ejected before it finds
  // the bottom, so a few per column make finding it likely.
  int coinsPerColumn = 4;
  int maxCoinsPerLevel = 20000;  // bound on work for pathological images
  static const ParamBindings<ConcavityParams>& bindings();  // its parameters, each key once
  static const ParamSpecList& specs() { return bindings().specs(); }
};

// Runs Algorithms 2-4 on every image in order; level i's coins start from
// level i-1's finals. Every coin's trajectory is recorded for display.
std::vector<ConcavityLevel> detectConcavities(const std::vector<PolarImage>& images,
                                              const ConcavityParams& p,
                                              const CancelToken& cancel = {});

// One coin on one image from (row, col): drop (Algorithm 3) until both borders
// are shape pixels, then explore (Algorithm 4) downwards choosing at random
// among the empty pixels of the next row between the borders, until ejected or
// stuck. `rngState` is advanced. Exposed for tests.
CoinTrajectory runCoin(const cv::Mat& occupied, int row, int col, std::uint64_t& rngState);

// Nearest shape pixels left and right of col in a row: -1 / cols for none (the
// image border).
void findBorders(const cv::Mat& occupied, int row, int col, int& left, int& right);

}  // namespace orchard::trunks
