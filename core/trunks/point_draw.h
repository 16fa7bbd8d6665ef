#pragma once
// Random choices that belong to the points, not to their positions in the
// cloud: a point's draw is a hash of its coordinates and a seed. Choosing the
// points with the smallest draws gives the same set (and, sorted by draw, the
// same order) whether the cloud is organized, shuffled or stripped of its
// NaNs, so those forms of one cloud get the same sample, the same RANSAC
// hypotheses and the same plane.
#include <Eigen/Core>
#include <cstdint>
#include <cstring>
#include <vector>

namespace orchard::trunks {

// murmur3's 32-bit finaliser.
inline std::uint32_t mixBits(std::uint32_t h) {
  h ^= h >> 16;
  h *= 0x85ebca6bu;
  h ^= h >> 13;
  h *= 0xc2b2ae35u;
  h ^= h >> 16;
  return h;
}

// The seed and a stream number (one per use), mixed once per run.
inline std::uint32_t drawSeed(long long seed, std::uint32_t stream) {
  return mixBits(static_cast<std::uint32_t>(seed) * 0x9e3779b9u + stream * 0x7f4a7c15u + 1u);
}

// Each coordinate's bits times its own odd constant, then one finaliser: the
// three products differ for any two distinct points (a multiplication by an
// odd number is a bijection), and the finaliser spreads them.
inline std::uint32_t pointDraw(const Eigen::Vector3f& q, std::uint32_t seedMix) {
  std::uint32_t x, y, z;
  std::memcpy(&x, &q[0], 4);
  std::memcpy(&y, &q[1], 4);
  std::memcpy(&z, &q[2], 4);
  return mixBits((x * 0x9e3779b1u) ^ (y * 0x85ebca77u) ^ (z * 0xc2b2ae3du) ^ seedMix);
}

// pointDraw of n points into draw[], and whether each is finite into ok[]
// (1 or 0), in a loop the compiler vectorises (cloned for AVX2).
void drawPoints(const Eigen::Vector3f* points, std::size_t n, std::uint32_t seedMix, std::uint32_t* draw,
                std::uint8_t* ok);

// The largest of n draws (0 when n == 0), in a loop cloned for AVX2. A
// sample's draws are spread evenly below it, so a threshold of
// (largest + 1) * k / n takes about k of them.
std::uint32_t largestDraw(const std::uint32_t* draw, std::size_t n);

// Where the `want` smallest draws end: keep a point whose draw is below
// `last`, and `ties` of those equal to it (the same point twice, or a 2^-32
// coincidence), in any order. eligible[i] == 0 excludes point i (nullptr: all
// are eligible). want must not exceed the eligible points. Linear: a histogram
// of the draws' top 16 bits, then a selection within one bin.
struct DrawCut {
  std::uint32_t last = 0;
  std::size_t ties = 0;
};
// `histogram` (65,536 bins, the eligible draws counted by their top 16 bits)
// saves the first pass when the caller counted them while drawing.
constexpr std::size_t kDrawBins = 65536;
DrawCut smallestDraws(const std::uint32_t* draw, const std::uint8_t* eligible, std::size_t n, std::size_t want,
                      const std::uint32_t* histogram = nullptr);

}  // namespace orchard::trunks
