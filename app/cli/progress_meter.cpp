#include "progress_meter.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <ostream>

#include "framework/errors.h"

namespace orchard::cli {

ProgressStyle progressStyle(const std::string& choice) {
  if (choice == "bar") return ProgressStyle::Bar;
  if (choice == "lines") return ProgressStyle::Lines;
  if (choice == "none") return ProgressStyle::None;
  if (choice == "auto") return ::isatty(STDERR_FILENO) ? ProgressStyle::Bar : ProgressStyle::Lines;
  throw ParamError("--progress: '" + choice + "' is not auto, bar, lines or none");
}

std::string progressText(std::size_t done, std::size_t total, std::size_t ranNow, double seconds, std::size_t failed) {
  std::string s = std::to_string(done) + "/" + std::to_string(total) + " frames";
  char buf[64];
  if (ranNow > 0 && seconds > 0) {
    const double rate = static_cast<double>(ranNow) / seconds;
    std::snprintf(buf, sizeof buf, rate >= 10 ? ", %.0f frames/s" : ", %.2g frames/s", rate);
    s += buf;
    if (done < total) {
      const long eta = std::lround(static_cast<double>(total - done) / rate);
      if (eta >= 3600) std::snprintf(buf, sizeof buf, ", ETA %ld:%02ld:%02ld", eta / 3600, eta / 60 % 60, eta % 60);
      else std::snprintf(buf, sizeof buf, ", ETA %ld:%02ld", eta / 60, eta % 60);
      s += buf;
    }
  }
  if (failed > 0) s += ", " + std::to_string(failed) + " failed";
  return s;
}

ProgressMeter::ProgressMeter(std::ostream& out, ProgressStyle style, std::string label)
    : out_(out), style_(style), label_(std::move(label)) {}

void ProgressMeter::update(std::size_t done, std::size_t total, std::size_t skipped, std::size_t failed) {
  done_ = done, total_ = total, skipped_ = skipped, failed_ = failed;
  if (style_ == ProgressStyle::None) return;
  const auto now = Clock::now();
  const double since = std::chrono::duration<double>(now - lastDrawn_).count();
  if (style_ == ProgressStyle::Bar) {
    if (!drawn_ || since >= 0.1) draw(false);
    return;
  }
  const std::size_t tenth = total > 0 ? done * 10 / total : 0;
  if (tenth > lastTenth_ || since >= 30) {
    lastTenth_ = tenth;
    if (done < total) draw(false);  // the end gets its line from finish()
  }
}

void ProgressMeter::finish() {
  if (style_ != ProgressStyle::None) draw(true);
}

void ProgressMeter::draw(bool last) {
  lastDrawn_ = Clock::now();
  drawn_ = true;
  const double seconds = std::chrono::duration<double>(lastDrawn_ - start_).count();
  const std::string text = progressText(done_, total_, done_ - skipped_, seconds, failed_) +
                           (skipped_ > 0 ? " (" + std::to_string(skipped_) + " already done)" : "");
  if (style_ == ProgressStyle::Lines) {
    out_ << label_ << ": " << text << "\n" << std::flush;
    return;
  }
  constexpr int kWidth = 30;
  const int filled = total_ > 0 ? static_cast<int>(kWidth * done_ / total_) : kWidth;
  // \r and a clear to the end of line: a shorter line leaves no tail.
  out_ << "\r" << label_ << " [" << std::string(filled, '#') << std::string(kWidth - filled, '-') << "] " << text
       << "\033[K" << (last ? "\n" : "") << std::flush;
}

}  // namespace orchard::cli
