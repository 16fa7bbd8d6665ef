#pragma once
// Progress of a long CLI run on stderr: on a terminal, one bar redrawn in
// place ("[#####-----] 12/40 frames  3.1/s  ETA 0:09"); into a log (Slurm's
// output file, GNU parallel's --results), plain lines: every 10 % of the
// frames or every 30 s, whichever comes first, and one at the end. The rate
// counts the frames run by this process (not those a resume skipped), over
// the wall-clock time since it started.
#include <chrono>
#include <cstddef>
#include <iosfwd>
#include <string>

namespace orchard::cli {

enum class ProgressStyle { Bar, Lines, None };
// "auto": a bar when stderr is a terminal, lines otherwise.
ProgressStyle progressStyle(const std::string& choice);

// "12/40 frames, 3.1 frames/s, ETA 0:09, 1 failed"
std::string progressText(std::size_t done, std::size_t total, std::size_t ranNow, double seconds, std::size_t failed);

class ProgressMeter {
 public:
  ProgressMeter(std::ostream& out, ProgressStyle style, std::string label);
  // `done` of `total` finished, `skipped` of them by a resume.
  void update(std::size_t done, std::size_t total, std::size_t skipped, std::size_t failed);
  void finish();  // the last state, and a newline after a bar

 private:
  using Clock = std::chrono::steady_clock;
  void draw(bool last);
  std::ostream& out_;
  ProgressStyle style_;
  std::string label_;
  Clock::time_point start_ = Clock::now(), lastDrawn_{};
  std::size_t done_ = 0, total_ = 0, skipped_ = 0, failed_ = 0, lastTenth_ = 0;
  bool drawn_ = false;
};

}  // namespace orchard::cli
