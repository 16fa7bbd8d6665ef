#pragma once
// One task's part of a batch: every n-th frame, starting at frame i (0-based),
// so that n tasks started with i = 0..n-1 (GNU parallel's `::: $(seq 0 7)`,
// a Slurm array's SLURM_ARRAY_TASK_ID) cover every frame exactly once, the
// same way on every machine. Interleaving, not ranges: frames recorded in
// order change slowly, so each shard gets a like share of slow frames.
#include <cstddef>
#include <string>

namespace orchard {

struct Shard {
  std::size_t index = 0;
  std::size_t count = 1;
  bool contains(std::size_t frame) const { return frame % count == index; }
  std::size_t framesOf(std::size_t total) const {  // how many of `total` frames are this shard's
    return total > index ? (total - index + count - 1) / count : 0;
  }
  std::string text() const { return std::to_string(index) + "/" + std::to_string(count); }
};

// "i/n" with 0 <= i < n (decimal whole numbers); ParamError naming --shard.
Shard parseShard(const std::string& text);

}  // namespace orchard
