// Coin dropping (Algorithms 2-4) on hand-drawn polar images.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <set>

#include "trunks/concavity.h"

using namespace orchard::trunks;

namespace {

// Builds a polar image from rows of text: '#' shape, '.' empty.
PolarImage draw(const std::vector<std::string>& rows) {
  PolarImage im;
  im.geometry.rows = static_cast<int>(rows.size());
  im.geometry.cols = static_cast<int>(rows[0].size());
  im.occupied = cv::Mat::zeros(im.geometry.rows, im.geometry.cols, CV_8U);
  for (int r = 0; r < im.geometry.rows; ++r)
    for (int c = 0; c < im.geometry.cols; ++c) im.occupied.at<std::uint8_t>(r, c) = rows[r][c] == '#';
  im.counts = im.occupied.clone();
  return im;
}

std::set<std::pair<int, int>> stuckPositions(const ConcavityLevel& level) {
  std::set<std::pair<int, int>> out;
  for (const auto& f : level.finals) out.insert({f.row, f.col});
  return out;
}

const std::vector<std::string> kV = {
    ".....................",
    ".....................",
    ".....................",
    "###...............###",
    "####.............####",
    "#####...........#####",
    "######.........######",
    "#######.......#######",
    "########.....########",
    "#########...#########",
    "##########.##########",
    "#####################",
    "#####################",
};

}  // namespace

TEST(Concavity, VShapeGivesItsKnownBottom) {
  ConcavityParams p;
  p.coinsPerColumn = 1;  // the paper's one coin per column
  const auto levels = detectConcavities({draw(kV)}, p);
  ASSERT_EQ(levels.size(), 1u);
  EXPECT_EQ(levels[0].coins.size(), 21u);  // one coin per column in I_1
  const auto stuck = stuckPositions(levels[0]);
  ASSERT_EQ(stuck.size(), 1u);
  EXPECT_EQ(*stuck.begin(), std::make_pair(10, 10));
  // Coins over the shape's solid flanks land on it and are ejected.
  EXPECT_FALSE(levels[0].coins[0].stuck());
  EXPECT_EQ(levels[0].coins[0].steps.back().event, CoinEvent::Ejected);
  EXPECT_EQ(levels[0].finals.size(), 15u);  // columns 3..17 all reach the bottom
}

TEST(Concavity, TrajectoryRecordsEveryEventInOrder) {
  std::uint64_t state = 7;
  const auto t = runCoin(draw(kV).occupied, 0, 10, state);
  ASSERT_GE(t.steps.size(), 5u);
  EXPECT_EQ(t.steps.front().event, CoinEvent::Start);
  EXPECT_EQ(t.steps[1].event, CoinEvent::Drop);
  bool entrance = false;
  for (std::size_t i = 1; i + 1 < t.steps.size(); ++i) {
    if (t.steps[i].event == CoinEvent::Entrance) {
      entrance = true;
      EXPECT_EQ(t.steps[i].row, 3);  // first row with shape on both sides
    }
    EXPECT_LE(t.steps[i].row, t.steps[i + 1].row);  // coins only move down
  }
  EXPECT_TRUE(entrance);
  EXPECT_EQ(t.steps.back().event, CoinEvent::Stuck);
}

TEST(Concavity, ConcavityOpenToTheImageBorderEjectsItsCoins) {
  // The empty region touches the left image border below the entrance row.
  const std::vector<std::string> open = {
      "...............",
      "#.............#",
      "##...........##",
      "..........#####",
      "........#######",
      "###############",
  };
  ConcavityParams p;
  const auto levels = detectConcavities({draw(open)}, p);
  EXPECT_TRUE(levels[0].finals.empty());
  int explored = 0;
  for (const auto& coin : levels[0].coins)
    for (const auto& s : coin.steps) explored += s.event == CoinEvent::Entrance;
  EXPECT_GT(explored, 0);  // they did enter, then got ejected
}

TEST(Concavity, RandomExplorationFindsBothBottomsOfNestedConcavities) {
  // One wide concavity holding two: a deterministic descent (e.g. always to the
  // middle of the next row) finds only one bottom.
  const std::vector<std::string> w = {
      "................................",
      "#..............................#",
      "##............................##",
      "###..........................###",
      "####.........######.........####",
      "#####.......########.......#####",
      "######.....##########.....######",
      "#######...############...#######",
      "########.##############.########",
      "################################",
  };
  std::set<std::pair<int, int>> found;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    ConcavityParams p;
    p.seed = seed;
    const auto s = stuckPositions(detectConcavities({draw(w)}, p)[0]);
    found.insert(s.begin(), s.end());
  }
  EXPECT_TRUE(found.count({8, 8})) << "left bottom";
  EXPECT_TRUE(found.count({8, 23})) << "right bottom";
  EXPECT_EQ(found.size(), 2u);
}

TEST(Concavity, SameSeedSameTrajectories) {
  const std::vector<std::string> w = {"..........", "#........#", "##.#..#.##", "##########"};
  ConcavityParams p;
  p.seed = 42;
  const auto a = detectConcavities({draw(w)}, p);
  const auto b = detectConcavities({draw(w)}, p);
  ASSERT_EQ(a[0].coins.size(), b[0].coins.size());
  for (std::size_t i = 0; i < a[0].coins.size(); ++i) {
    ASSERT_EQ(a[0].coins[i].steps.size(), b[0].coins[i].steps.size());
    for (std::size_t k = 0; k < a[0].coins[i].steps.size(); ++k)
      EXPECT_EQ(a[0].coins[i].steps[k].col, b[0].coins[i].steps[k].col);
  }
}

TEST(Concavity, FineLevelCoinsStartInsideTheCoarseFinalArea) {
  // I_1: 4x4 pixels of 1 m x 1 deg; I_2 at 10x finer. One final at I_1 (2, 1).
  PolarImage coarse = draw({"....", "#..#", "#.##", "####"});
  coarse.geometry.mu = 1;
  coarse.geometry.thetaDeg = 1;
  coarse.geometry.bearingMaxDeg = 2;
  PolarImage fine;
  fine.geometry = coarse.geometry;
  fine.geometry.mu = 0.1;
  fine.geometry.thetaDeg = 0.1;
  fine.geometry.rows = 40;
  fine.geometry.cols = 40;
  cv::resize(coarse.occupied, fine.occupied, cv::Size(40, 40), 0, 0, cv::INTER_NEAREST);
  fine.counts = fine.occupied.clone();
  ConcavityParams p;
  p.coinsPerFinal = 5;
  p.coinsPerColumn = 1;
  const auto levels = detectConcavities({coarse, fine}, p);
  ASSERT_FALSE(levels[0].finals.empty());
  ASSERT_FALSE(levels[1].coins.empty());
  for (const auto& coin : levels[1].coins) {
    const auto& s = coin.steps.front();
    EXPECT_GE(s.row, 20);
    EXPECT_LT(s.row, 30);
    EXPECT_GE(s.col, 10);
    EXPECT_LT(s.col, 20);
  }
  for (const auto& f : levels[1].finals) EXPECT_EQ(f.row, 29);  // bottom of the fine concavity
}
