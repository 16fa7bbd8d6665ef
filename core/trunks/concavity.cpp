#include "trunks/concavity.h"

#include "trunks/sampling.h"

#include <algorithm>
#include <cmath>

#include "framework/rng.h"

namespace orchard::trunks {

const char* coinEventName(CoinEvent e) {
  switch (e) {
    case CoinEvent::Start: return "start";
    case CoinEvent::Drop: return "drop";
    case CoinEvent::Entrance: return "entrance";
    case CoinEvent::Explore: return "explore";
    case CoinEvent::Ejected: return "ejected";
    case CoinEvent::Stuck: return "stuck";
  }
  return "?";
}

Rgb coinEventColour(CoinEvent e) {
  switch (e) {
    case CoinEvent::Start: return {0, 200, 0};
    case CoinEvent::Drop: return {255, 255, 255};
    case CoinEvent::Entrance: return {160, 0, 200};
    case CoinEvent::Explore: return {0, 230, 230};
    case CoinEvent::Ejected: return {255, 140, 0};
    case CoinEvent::Stuck: return {230, 0, 0};
  }
  return {255, 255, 255};
}

const ParamBindings<ConcavityParams>& ConcavityParams::bindings() {
  static const auto bindings = ParamBindings<ConcavityParams>()
      .add(&ConcavityParams::coinsPerColumn, ParamSpec::integer("coins_per_column", "Coins per column of I_1", 4, 1, 50, "coins",
                         "Coins dropped from the top of each column of I_1 (paper: 1)."))
      .add(&ConcavityParams::coinsPerFinal, ParamSpec::integer("coins_per_final", "Coins per final position", 3, 1, 100, "coins",
                         "Coins started in I_i inside the area of each distinct final position "
                         "of I_{i-1} (paper: 1 per final coin)."))
      .use(&ConcavityParams::seed, SamplingParams::bindings(), &SamplingParams::seed);
  return bindings;
}

void findBorders(const cv::Mat& occ, int row, int col, int& left, int& right) {
  const std::uint8_t* r = occ.ptr<std::uint8_t>(row);
  left = col - 1;
  while (left >= 0 && !r[left]) --left;
  right = col + 1;
  while (right < occ.cols && !r[right]) ++right;
}

CoinTrajectory runCoin(const cv::Mat& occ, int row, int col, std::uint64_t& rngState) {
  CoinTrajectory t;
  const auto push = [&](int r, int c, CoinEvent e) {
    t.steps.push_back({static_cast<std::int16_t>(r), static_cast<std::int16_t>(c), e});
  };
  push(row, col, CoinEvent::Start);
  if (occ.at<std::uint8_t>(row, col)) {
    push(row, col, CoinEvent::Ejected);
    return t;
  }
  // Algorithm 3: drop while a border is the image border.
  int left, right;
  for (;;) {
    findBorders(occ, row, col, left, right);
    if (left >= 0 && right < occ.cols) break;
    if (row + 1 >= occ.rows || occ.at<std::uint8_t>(row + 1, col)) {
      push(row, col, CoinEvent::Ejected);  // landed on shape, or fell out of the image
      return t;
    }
    ++row;
    push(row, col, CoinEvent::Drop);
  }
  push(row, col, CoinEvent::Entrance);
  // Algorithm 4: explore. The paper's text says the candidates are the
  // "non-null pixels of the next row within the borders", but a coin can only
  // move into empty space: we read it as the empty (null) pixels, which is what
  // its Fig. 5(c) shows.
  Rng rng(rngState);
  std::vector<int> candidates;
  for (;;) {
    findBorders(occ, row, col, left, right);
    if (left < 0 || right >= occ.cols || row + 1 >= occ.rows) {
      push(row, col, CoinEvent::Ejected);  // the concavity opens to the image border
      break;
    }
    candidates.clear();
    const std::uint8_t* next = occ.ptr<std::uint8_t>(row + 1);
    for (int c = left + 1; c < right; ++c)
      if (!next[c]) candidates.push_back(c);
    if (candidates.empty()) {
      push(row, col, CoinEvent::Stuck);
      break;
    }
    col = candidates[rng.below(static_cast<std::uint32_t>(candidates.size()))];
    ++row;
    push(row, col, CoinEvent::Explore);
  }
  rngState = rng.next();
  return t;
}

namespace {

// Algorithm 2 for i >= 2: random empty pixels inside the area of each final
// coin of the previous image, converted to this image's resolution. Starting
// on a shape pixel would only eject the coin at once, so only empty pixels are
// drawn (if the area has none, that final starts no coin).
std::vector<CoinStep> startsFromFinals(const std::vector<CoinStep>& finals, const PolarGeometry& from,
                                       const PolarImage& to, int perFinal, Rng& rng) {
  std::vector<CoinStep> starts;
  const PolarGeometry& g = to.geometry;
  std::vector<std::pair<int, int>> empty;
  for (const CoinStep& f : finals) {
    const double rNear = from.rangeNearEdge(f.row), rFar = rNear + from.mu;
    const double bLeft = from.bearingMaxDeg - f.col * from.thetaDeg;
    const double bRight = bLeft - from.thetaDeg;
    const int r0 = std::max(0, g.rowOfRange(rFar - 1e-9)), r1 = std::min(g.rows - 1, g.rowOfRange(rNear + 1e-9));
    const int c0 = std::max(0, g.colOfBearing(bLeft - 1e-9)), c1 = std::min(g.cols - 1, g.colOfBearing(bRight + 1e-9));
    empty.clear();
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c)
        if (!to.occupied.at<std::uint8_t>(r, c)) empty.emplace_back(r, c);
    if (empty.empty()) continue;
    for (int k = 0; k < perFinal; ++k) {
      const auto& [r, c] = empty[rng.below(static_cast<std::uint32_t>(empty.size()))];
      starts.push_back({static_cast<std::int16_t>(r), static_cast<std::int16_t>(c), CoinEvent::Start});
    }
  }
  return starts;
}

}  // namespace

std::vector<ConcavityLevel> detectConcavities(const std::vector<PolarImage>& images,
                                              const ConcavityParams& p, const CancelToken& cancel) {
  std::vector<ConcavityLevel> levels(images.size());
  Rng rng = Rng::stream(p.seed, 5);
  for (std::size_t i = 0; i < images.size(); ++i) {
    const PolarImage& im = images[i];
    std::vector<CoinStep> starts;
    if (i == 0) {
      for (int c = 0; c < im.geometry.cols; ++c)
        for (int k = 0; k < p.coinsPerColumn; ++k) starts.push_back({0, static_cast<std::int16_t>(c), CoinEvent::Start});
    } else {
      // Distinct final pixels only: with several coins per column many coins
      // stick in the same pixel, and exploring its area once per coin would
      // repeat the same work (the fine coins are random anyway).
      std::vector<CoinStep> distinct = levels[i - 1].finals;
      std::sort(distinct.begin(), distinct.end(), [](const CoinStep& a, const CoinStep& b) {
        return a.row != b.row ? a.row < b.row : a.col < b.col;
      });
      distinct.erase(std::unique(distinct.begin(), distinct.end(),
                                 [](const CoinStep& a, const CoinStep& b) { return a.row == b.row && a.col == b.col; }),
                     distinct.end());
      starts = startsFromFinals(distinct, images[i - 1].geometry, im, p.coinsPerFinal, rng);
    }
    if (static_cast<int>(starts.size()) > p.maxCoinsPerLevel) starts.resize(static_cast<std::size_t>(p.maxCoinsPerLevel));
    ConcavityLevel& L = levels[i];
    L.coins.reserve(starts.size());
    for (std::size_t k = 0; k < starts.size(); ++k) {
      if ((k & 63) == 0) cancel.check();
      std::uint64_t state = rng.next();
      L.coins.push_back(runCoin(im.occupied, starts[k].row, starts[k].col, state));
      if (L.coins.back().stuck()) L.finals.push_back(L.coins.back().steps.back());
    }
  }
  return levels;
}

}  // namespace orchard::trunks
